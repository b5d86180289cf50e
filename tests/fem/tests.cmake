# The finite-element suite links granpen::fem (PETSc, MPI), which the other suites do not, and
# PETSc itself for the solver-environment test.
target_link_libraries(${test_target} PRIVATE granpen::fem PkgConfig::PETSC MPI::MPI_C)
