# granpen::closedform: the WG-MALT closed form (K_phi, K_c, beta, f(Theta), the force-depth
# curve) and its inverse (phi and C' fitted to a measured curve). GSL quadrature and root finding.
granpen_add_library(closedform
  DEPENDS granpen::core
  PUBLIC_LIBS Eigen3::Eigen GSL::gsl)
