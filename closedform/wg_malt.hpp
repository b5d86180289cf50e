#pragma once
// WG-MALT: the closed-form resistive force on a cone pushed into a dry or wet granular layer,
// F_wet = f(Theta) K_phi rho_g psi g V_p + K_c C' S_p  (Eq. 11, Iikawa & Katsuragi 2024).
// Angles in radians, SI units throughout. See docs/theory/wg-malt.md for the derivation and
// for the reconstruction of A(eta, phi), which the paper's Appendix A leaves out.
#include <cstddef>

namespace granpen::wgmalt {

/// Reissner's plane-strain surcharge factor N_q = (1 + sin phi)/(1 - sin phi) e^{pi tan phi}.
// Eq. (1) of Iikawa & Katsuragi (2024); Reissner (1924).
double reissner_nq(double phi);

/// Stagnant-zone half-angle beta = pi/4 - phi/2.
// Eq. (8), Iikawa & Katsuragi (2024).
double stagnant_half_angle(double phi);

/// ln A(eta, phi): the axisymmetric correction along the frozen planar net, ending on the
/// stagnant-zone surface OB at radius eta R (eta in [0, 1]). GSL adaptive quadrature (QAG,
/// relative tolerance 1e-12). Reconstruction of the missing Eqs. (A7)-(A9); derivation in
/// docs/theory/wg-malt.md section 2.
double ln_A(double eta, double phi);
double A(double eta, double phi);

/// ln A by the literal step-by-step integration of Eq. (A6) along the frozen planar path
/// (passive triangle J1, log-spiral fan J2, end on OB), midpoint rule with `steps` steps per
/// segment and one Richardson extrapolation (2 x steps). Independent of the closed form above;
/// the two must agree to about 1e-6 (test and link to the slip-line solver).
// Eq. (A6), Iikawa & Katsuragi (2024).
/// With `axisymmetric` false the 1/r terms of (A6) are dropped: the plane-strain net, ln A = 0.
double ln_A_frozen_path(double eta, double phi, std::size_t steps = 4000,
                        bool axisymmetric = true);

/// K_phi from the step-by-step path integration (eta by Gauss-Legendre, `eta_nodes` nodes).
/// Slow; for verification of K_phi and of the planar limit (axisymmetric = false gives N_q).
double K_phi_frozen_path(double phi, bool axisymmetric, std::size_t eta_nodes = 48,
                         std::size_t steps = 1000);

/// sigma_z on the stagnant-zone surface OB at radius eta R on the frozen planar net, for a
/// cohesion C' and a surcharge P on the free surface (MALT's virtual pressure):
/// sigma_z = (P + C' cot phi) N_q A(eta, phi) - C' cot phi (compression positive).
// Eqs. (A1)-(A6), Iikawa & Katsuragi (2024).
double frozen_net_sigma_z(double eta, double phi, double cohesion, double surcharge);

/// K_phi = 2 N_q \int_0^1 eta A(eta, phi) d eta by nested adaptive GSL quadrature (QAG, ~1e-11):
/// the reference evaluation.
// Eq. (1), Iikawa & Katsuragi (2024).
double K_phi_adaptive(double phi);
/// The same integral by fixed Gauss-Legendre rules (graded in eta, geometric pieces in the fan
/// near the apex), verified against K_phi_adaptive to 1e-9 relative; several times faster.
double K_phi_uncached(double phi);
/// K_phi with a thread-safe cache keyed on phi.
double K_phi(double phi);
/// K_phi with the axisymmetric term switched off (A = 1): the planar limit, equal to N_q.
double K_phi_planar(double phi);

/// K_c = (K_phi - 1) cot phi.
// Eq. (12), Iikawa & Katsuragi (2024).
double K_c(double phi);

/// Correction for blunt cones: f = tan Theta / tan beta for Theta > beta, else 1.
// Eq. (8), Iikawa & Katsuragi (2024).
double f_theta(double half_angle, double phi);

/// A cone of half-angle Theta (at the tip) and base radius R.
struct Cone {
  double half_angle = 0.0;  // Theta [rad], in (0, pi/2)
  double radius = 0.0;      // R [m], > 0
};

/// Penetrated geometry at tip depth z_p below the free surface.
struct Penetration {
  double R_p = 0.0;  // radius of the cone section at the surface [m]
  double V_p = 0.0;  // penetrated volume [m^3]
  double S_p = 0.0;  // projected area at the surface [m^2]
};

/// Eq. (13): R_p = z_p tan Theta, V_p = pi z_p^3 tan^2 Theta / 3, S_p = pi R_p^2, up to full
/// burial (R_p = R); beyond it V_p adds the cylinder of radius R above the cone and S_p = pi R^2.
Penetration penetration(const Cone& cone, double depth);

/// Depth at which the cone is fully buried, R / tan Theta.
double burial_depth(const Cone& cone);

/// What the model needs to know of the layer.
struct Layer {
  double friction_angle = 0.0;    // phi [rad]
  double density = 0.0;           // rho_g [kg/m^3], grain density
  double packing_fraction = 0.0;  // psi
  double cohesion = 0.0;          // C' [Pa]
  double gravity = 9.8;           // g [m/s^2]
};

struct Forces {
  double F_dry = 0.0;  // f(Theta) K_phi rho_g psi g V_p [N], Eq. (10)
  double F_C = 0.0;    // K_c C' S_p [N]
  double F_wet = 0.0;  // F_dry + F_C, Eq. (11)
};

/// The WG-MALT coefficients for one layer and cone.
struct Coefficients {
  double K_phi = 0.0;
  double K_c = 0.0;
  double beta = 0.0;     // [rad]
  double f_theta = 0.0;
};

Coefficients coefficients(const Cone& cone, const Layer& layer);
Forces forces(const Coefficients& k, const Layer& layer, const Penetration& p);

}  // namespace granpen::wgmalt
