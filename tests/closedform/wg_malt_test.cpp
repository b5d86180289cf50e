// WG-MALT closed form against the reference values of shared/theory/wg-malt.md section 3
// (converged quadrature), the printed values of Iikawa & Katsuragi (2024), and identities.
#include "closedform/wg_malt.hpp"

#include <cmath>
#include <numbers>

#include <gsl/gsl_integration.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace granpen::wgmalt {
namespace {

constexpr double kRefRelTol = 1e-6;  // the reference table carries 7 significant digits

struct RefRow { double phi_deg, A0, A25, A50, A75, int_eta_A, K_phi, K_c; };
constexpr RefRow kReference[] = {
    {21, 3.218662, 2.391757, 1.944134, 1.522232, 0.826935, 11.694130, 27.859160},
    {30, 5.556878, 3.742050, 2.836705, 2.015188, 1.139522, 41.936972, 70.904916},
};

void expect_rel(double actual, double expected, double tol) {
  EXPECT_NEAR(actual, expected, tol * std::abs(expected)) << "expected " << expected;
}

TEST(WgMalt, ReferenceTable) {
  for (const auto& r : kReference) {
    const double phi = r.phi_deg * kDegree;
    SCOPED_TRACE(r.phi_deg);
    // A and the eta integral are tabulated to 6 decimals: compare to half a unit in the last place.
    EXPECT_NEAR(A(0.0, phi), r.A0, 5e-7);
    EXPECT_NEAR(A(0.25, phi), r.A25, 5e-7);
    EXPECT_NEAR(A(0.5, phi), r.A50, 5e-7);
    EXPECT_NEAR(A(0.75, phi), r.A75, 5e-7);
    EXPECT_NEAR(K_phi(phi) / (2.0 * reissner_nq(phi)), r.int_eta_A, 5e-7);
    expect_rel(K_phi(phi), r.K_phi, kRefRelTol);
    expect_rel(K_c(phi), r.K_c, kRefRelTol);
  }
}

TEST(WgMalt, Sweep) {
  struct { double phi_deg, K_phi, K_c; } sweep[] = {
      {10, 3.034, 11.537}, {15, 5.481, 16.723}, {20, 10.262, 25.447}, {25, 20.132, 41.028},
      {35, 94.379, 133.359}, {40, 234.833, 278.672}, {45, 667.284, 666.284}};
  for (const auto& s : sweep) {
    EXPECT_NEAR(K_phi(s.phi_deg * kDegree), s.K_phi, 5e-4) << s.phi_deg;
    EXPECT_NEAR(K_c(s.phi_deg * kDegree), s.K_c, 5e-4) << s.phi_deg;
  }
}

TEST(WgMalt, AIsOneAtTheRimAndFiniteAtTheApex) {
  for (double deg : {5.0, 21.0, 30.0, 45.0, 60.0}) {
    EXPECT_EQ(A(1.0, deg * kDegree), 1.0);
    EXPECT_TRUE(std::isfinite(A(0.0, deg * kDegree)));
    // Continuity at the apex: A(eta) -> A(0) as eta -> 0.
    EXPECT_NEAR(A(1e-9, deg * kDegree), A(0.0, deg * kDegree), 1e-6 * A(0.0, deg * kDegree));
  }
}

TEST(WgMalt, QuadratureIsConvergedTo1e9) {
  // K_phi from an independent nested Gauss-Legendre rule of high order must agree to 1e-9.
  for (double deg : {15.0, 21.0, 30.0, 40.0}) {
    const double phi = deg * kDegree;
    const std::size_t n = 96;
    gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(n);
    // The eta integrand is smooth but varies fastest near eta = 0: grade with eta = u^2.
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double u = 0.0, w = 0.0;
      gsl_integration_glfixed_point(0.0, 1.0, i, &u, &w, t);
      const double eta = u * u;
      sum += w * 2.0 * u * eta * A(eta, phi);
    }
    gsl_integration_glfixed_table_free(t);
    expect_rel(K_phi_adaptive(phi), 2.0 * reissner_nq(phi) * sum, 1e-9);
  }
}

TEST(WgMalt, FastKphiMatchesAdaptive) {
  // The fixed-rule K_phi (the one used everywhere) against nested adaptive QAG, over the whole
  // allowed range of phi.
  for (double deg = 1.0; deg <= 60.0; deg += 1.0) {
    const double phi = deg * kDegree;
    expect_rel(K_phi_uncached(phi), K_phi_adaptive(phi), 1e-9);
  }
}

TEST(WgMalt, PrintedCoefficientsWithinOnePercent) {
  // Iikawa & Katsuragi (2024): K_phi = 11.7, K_c = 27.7 (SPHERICAL, 21 deg); K_c = 70.4 (ANGULAR, 30 deg).
  expect_rel(K_phi(21 * kDegree), 11.7, 0.01);
  expect_rel(K_c(21 * kDegree), 27.7, 0.01);
  expect_rel(K_c(30 * kDegree), 70.4, 0.01);
  // beta printed as 34.5 and 30.0 deg.
  EXPECT_NEAR(stagnant_half_angle(21 * kDegree) / kDegree, 34.5, 1e-12);
  EXPECT_NEAR(stagnant_half_angle(30 * kDegree) / kDegree, 30.0, 1e-12);
}

TEST(WgMalt, PrintedAngularPairViolatesEq12) {
  // The paper prints K_phi = 35.2 and K_c = 70.4 for ANGULAR; Eq. (12) would need
  // K_c = (35.2 - 1) cot 30 deg = 59.2, 16 % below the printed 70.4.
  const double kc_from_printed = (35.2 - 1.0) / std::tan(30 * kDegree);
  EXPECT_NEAR(kc_from_printed, 59.236, 1e-3);
  EXPECT_GT(std::abs(kc_from_printed - 70.4) / 70.4, 0.15);
  // The reconstruction satisfies Eq. (12) and lands within 1 % of the printed K_c, and 16 % above
  // the printed K_phi: 35.2 is the odd one out.
  EXPECT_GT((K_phi(30 * kDegree) - 35.2) / 35.2, 0.15);
}

TEST(WgMalt, CohesiveTermReproducesKcIdentity) {
  // The cohesive force from sigma_z on OB (weightless, no surcharge), integrated over the
  // projected area, divided by C' pi R^2, must equal (K_phi - 1) cot phi to round-off.
  for (double deg : {10.0, 21.0, 30.0, 45.0}) {
    const double phi = deg * kDegree;
    const double c = 1234.5;
    const std::size_t n = 64;
    gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(n);
    double sum = 0.0, sum_a = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double u = 0.0, w = 0.0;
      gsl_integration_glfixed_point(0.0, 1.0, i, &u, &w, t);
      const double eta = u * u;
      sum += w * 2.0 * u * frozen_net_sigma_z(eta, phi, c, 0.0) * 2.0 * eta;
      sum_a += w * 2.0 * u * 2.0 * reissner_nq(phi) * eta * A(eta, phi);
    }
    gsl_integration_glfixed_table_free(t);
    const double kc_from_force = sum / c;
    const double kc_identity = (sum_a - 1.0) / std::tan(phi);
    EXPECT_NEAR(kc_from_force, kc_identity, 1e-12 * kc_identity) << deg;
    expect_rel(kc_from_force, K_c(phi), 1e-8);
  }
}

TEST(WgMalt, FrozenPathIntegrationMatchesClosedForm) {
  for (double deg : {5.0, 21.0, 30.0, 45.0}) {
    for (double eta : {0.0, 0.01, 0.25, 0.5, 0.9, 0.999}) {
      const double phi = deg * kDegree;
      EXPECT_NEAR(ln_A_frozen_path(eta, phi), ln_A(eta, phi), 1e-6) << deg << " " << eta;
    }
  }
}

TEST(WgMalt, FrozenPathIsSecondOrder) {
  // The midpoint march is second order and ln_A_frozen_path extrapolates (n, 2n) once, which
  // cancels the h^2 term: halving the step must then cut the error by far more than the factor 4
  // of a plain second-order rule (8 is required here).
  const double phi = 30 * kDegree, eta = 0.3;
  const double exact = ln_A(eta, phi);
  const double e1 = std::abs(ln_A_frozen_path(eta, phi, 50) - exact);
  const double e2 = std::abs(ln_A_frozen_path(eta, phi, 100) - exact);
  EXPECT_LT(e2, e1 / 8.0);
}

TEST(WgMalt, PlanarLimitGivesReissner) {
  // With the axisymmetric 1/r terms of (A6) off, the frozen net is the Prandtl-Reissner one:
  // A = 1 everywhere and K_phi = N_q.
  for (double deg : {10.0, 21.0, 30.0}) {
    const double phi = deg * kDegree;
    EXPECT_NEAR(ln_A_frozen_path(0.2, phi, 200, false), 0.0, 1e-13);
    EXPECT_NEAR(K_phi_frozen_path(phi, false, 16, 50), reissner_nq(phi), 1e-12 * reissner_nq(phi));
    EXPECT_DOUBLE_EQ(K_phi_planar(phi), reissner_nq(phi));
    // And the axisymmetric path integration reproduces K_phi.
    EXPECT_NEAR(K_phi_frozen_path(phi, true, 48, 400), K_phi(phi), 1e-6 * K_phi(phi));
  }
  // Reissner N_q = e^{pi tan phi} tan^2(pi/4 + phi/2), the classical form.
  const double phi = 30 * kDegree;
  EXPECT_NEAR(reissner_nq(phi),
              std::exp(std::numbers::pi * std::tan(phi)) *
                  std::pow(std::tan(std::numbers::pi / 4 + phi / 2), 2),
              1e-12 * reissner_nq(phi));
  EXPECT_NEAR(reissner_nq(phi), 18.4011, 1e-4);
}

TEST(WgMalt, StagnantZoneCorrection) {
  const double phi = 30 * kDegree;  // beta = 30 deg
  EXPECT_EQ(f_theta(15 * kDegree, phi), 1.0);
  EXPECT_EQ(f_theta(30 * kDegree, phi), 1.0);
  EXPECT_NEAR(f_theta(75 * kDegree, phi), std::tan(75 * kDegree) / std::tan(30 * kDegree), 1e-14);
  EXPECT_NEAR(f_theta(60 * kDegree, phi), 3.0, 1e-12);
}

TEST(WgMalt, PenetrationGeometry) {
  const Cone cone{30 * kDegree, 28.6e-3};
  const double h = burial_depth(cone);
  EXPECT_NEAR(h, 28.6e-3 / std::tan(30 * kDegree), 1e-15);
  const Penetration p = penetration(cone, 0.5 * h);
  EXPECT_NEAR(p.R_p, 0.5 * cone.radius, 1e-15);
  EXPECT_NEAR(p.V_p, std::numbers::pi * std::pow(0.5 * h, 3) / 9.0, 1e-18);  // tan^2 30 = 1/3
  EXPECT_NEAR(p.S_p, std::numbers::pi * std::pow(0.5 * cone.radius, 2), 1e-18);
  // After burial: whole cone plus the cylinder above it; S_p = pi R^2.
  const Penetration q = penetration(cone, h + 0.01);
  const double cone_volume = std::numbers::pi * cone.radius * cone.radius * h / 3.0;
  EXPECT_NEAR(q.V_p, cone_volume + std::numbers::pi * cone.radius * cone.radius * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(q.S_p, std::numbers::pi * cone.radius * cone.radius);
  EXPECT_DOUBLE_EQ(q.R_p, cone.radius);
  // Continuous at burial.
  EXPECT_NEAR(penetration(cone, h).V_p, cone_volume, 1e-18);
  EXPECT_THROW(penetration(cone, -1.0), InputError);
  EXPECT_THROW(penetration(cone, std::nan("")), InputError);
}

TEST(WgMalt, ForcesFollowEq11) {
  const Cone cone{60 * kDegree, 42.9e-3};
  Layer layer{30 * kDegree, 2500.0, 0.6, 490.0, 9.8};
  const Coefficients k = coefficients(cone, layer);
  const Penetration p = penetration(cone, 0.01);
  const Forces f = forces(k, layer, p);
  EXPECT_NEAR(f.F_dry, 3.0 * K_phi(layer.friction_angle) * 2500 * 0.6 * 9.8 * p.V_p, 1e-12);
  EXPECT_NEAR(f.F_C, K_c(layer.friction_angle) * 490.0 * p.S_p, 1e-12);
  EXPECT_DOUBLE_EQ(f.F_wet, f.F_dry + f.F_C);
  layer.friction_angle = 61 * kDegree;
  EXPECT_THROW(coefficients(cone, layer), InputError);
  EXPECT_THROW(coefficients(Cone{90 * kDegree, 0.01}, Layer{0.5, 1, 0.5, 0, 9.8}), InputError);
  EXPECT_THROW(coefficients(Cone{0.5, 0.0}, Layer{0.5, 1, 0.5, 0, 9.8}), InputError);
}

}  // namespace
}  // namespace granpen::wgmalt
