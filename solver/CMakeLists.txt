granpen_add_library(solver
  DEPENDS granpen::core granpen::mesh
  PUBLIC_LIBS Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX)
