# PETSc (finite-element cross-check, solver/fem_*): Debian's petsc-dev through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
# PETSc's pkg-config file leaves out its MPI (OpenMPI): mpi.h and libmpi come from here.
find_package(MPI REQUIRED COMPONENTS C)
granpen_add_library(solver
  DEPENDS granpen::core granpen::mesh
  PUBLIC_LIBS Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX PkgConfig::PETSC MPI::MPI_C)
