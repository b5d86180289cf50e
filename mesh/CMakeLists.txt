find_package(CGAL REQUIRED)
granpen_add_library(mesh DEPENDS granpen::core PUBLIC_LIBS CGAL::CGAL)
