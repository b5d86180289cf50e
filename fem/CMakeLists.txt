# granpen::fem: the elasto-plastic finite-element cross-check (P2 triangles, Mohr-Coulomb return
# mapping, PETSc SNES) with its CGAL mesher. PETSc and MPI are private to this library: its
# headers expose neither, and only the programs that run FE (granpen-fem, tests/fem, bench) link
# it, so `granpen` itself loads neither.
# PkgConfig::PETSC and MPI::MPI_C are found in the top-level CMakeLists.txt.
granpen_add_library(fem
  DEPENDS granpen::core granpen::mesh
  PUBLIC_LIBS Eigen3::Eigen CGAL::CGAL
  PRIVATE_LIBS PkgConfig::PETSC MPI::MPI_C)
