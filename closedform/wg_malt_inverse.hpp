#pragma once
// The inverse of WG-MALT: the friction angle phi and the cohesion C' of a layer from a measured
// force-depth curve of a known cone, density and packing fraction.
//
// The model F(z) = f(Theta; phi) K_phi(phi) rho psi g V_p(z) + K_c(phi) C' S_p(z) is linear in
// a = f K_phi rho psi g and b = K_c C'. The fit is therefore a weighted linear least-squares
// problem for (a, b) (iteratively reweighted for relative errors), followed by the exact
// inversion of the monotone a(phi) and C' = b / K_c(phi); the uncertainties follow from the
// covariance of (a, b) by the delta method, as Student-t intervals.
#include <vector>

#include "closedform/wg_malt.hpp"

namespace granpen::wgmalt {

enum class Weighting {
  kRelative,  // residuals relative to the model force (constant relative noise)
  kUniform,   // plain residuals (constant absolute noise)
};

struct InverseOptions {
  Weighting weighting = Weighting::kRelative;
  double confidence = 0.95;          // two-sided confidence level of the intervals
  double min_depth_ratio = 2.0;      // z_max / z_min needed to separate the z^3 and z^2 terms
  std::size_t min_points = 4;
};

struct InverseResult {
  double phi = 0.0;                  // [rad]
  double phi_se = 0.0;               // standard error [rad]
  double phi_lo = 0.0, phi_hi = 0.0; // interval [rad]
  double cohesion = 0.0;             // C' [Pa]
  double cohesion_se = 0.0;
  double cohesion_lo = 0.0, cohesion_hi = 0.0;
  double a = 0.0, b = 0.0;           // fitted friction and cohesion coefficients [N/m^3], [N/m^2]
  double rms_residual = 0.0;         // weighted RMS residual (relative for kRelative) [-] or [N]
  double rms_residual_N = 0.0;       // RMS residual in newtons
  std::size_t points = 0;            // points used (depth > 0)
  std::size_t dof = 0;
  double t_quantile = 0.0;
  Coefficients coefficients;         // at the fitted phi
};

/// Fits phi and C'; `layer.friction_angle` and `layer.cohesion` are ignored (they are the unknowns).
/// Throws InputError when the curve cannot determine them (too few points, depth range too
/// short, a negative friction term, a friction term outside phi in (0, 60] deg).
InverseResult invert(const Cone& cone, const Layer& layer, const std::vector<double>& depth,
                     const std::vector<double>& force, const InverseOptions& options = {});

/// a(phi) = f(Theta; phi) K_phi(phi) rho psi g, the coefficient of V_p.
double friction_coefficient(const Cone& cone, const Layer& layer, double phi);

}  // namespace granpen::wgmalt
