# granpen::mesh: what the slip-line and finite-element parts share: the constrained Delaunay
# triangulation of a region (CGAL) and the VTK writer of meshes with point and cell data.
find_package(CGAL REQUIRED)
granpen_add_library(mesh DEPENDS granpen::core PUBLIC_LIBS CGAL::CGAL)
