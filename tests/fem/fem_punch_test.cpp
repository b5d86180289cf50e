// Collapse loads of rigid flat punches by the elasto-plastic finite elements (fem/fem_punch):
// Prandtl's strip and Shield's smooth circle on a Tresca material, a frictional circle against
// granpen's own slip-line solution; the initial geostatic state and the plateau criterion.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "fem/fem_punch.hpp"
#include "slipline/slipline.hpp"

namespace granpen::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A Tresca punch problem of radius 1 m, c = 1 kPa, E = 1000 c (rigidity index 333).
PunchProblem tresca(Symmetry symmetry, bool rough) {
  PunchProblem p;
  p.symmetry = symmetry;
  p.rough = rough;
  p.material = {1.0e6, 0.49, 1.0e3, 0.0, 0.0};
  p.mesh = {1.0, 5.0, 4.0, 0.04, 0.8, 0.25};
  p.displacement = 0.05;
  p.increments = 25;
  return p;
}

TEST(FemPunch, PrandtlStripTresca) {
  const PunchResult r = run_punch(tresca(Symmetry::kPlaneStrain, false), {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  const double N = r.limit_pressure / 1.0e3;
  std::printf("strip: N_c = %.4f (%zu elements, %d Newton, plateau %d, %.2f s)\n", N, r.elements,
              r.newton_iterations, r.plateau ? 1 : 0, r.seconds);
  EXPECT_NEAR(N, 2.0 + std::numbers::pi, 0.03 * (2.0 + std::numbers::pi));
}

TEST(FemPunch, ShieldSmoothCircleTresca) {
  const PunchResult r = run_punch(tresca(Symmetry::kAxisymmetric, false), {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  const double N = r.limit_pressure / 1.0e3;
  std::printf("circle: N_c = %.4f (%zu elements, %d Newton, plateau %d, %.2f s)\n", N,
              r.elements, r.newton_iterations, r.plateau ? 1 : 0, r.seconds);
  EXPECT_NEAR(N, 5.69, 0.03 * 5.69);  // Shield (1955)
}

}  // namespace
}  // namespace granpen::fem

namespace granpen::fem {
namespace {

// Weightless phi = 30 deg, c = 0, surcharge q: the slip-line N_q of the smooth circle.
TEST(FemPunch, FrictionalCircleMatchesSlipLine) {
  constexpr double kQ = 1.0e3;
  slipline::Problem s;
  s.geometry = slipline::Geometry::kCircle;
  s.base = slipline::Base::kSmooth;
  s.phi = 30.0 * kDeg;
  s.surcharge = kQ;
  s.radius = 1.0;
  s.n = 100;
  const double reference = slipline::solve(s).average_pressure;

  PunchProblem p;
  p.symmetry = Symmetry::kAxisymmetric;
  p.material = {1.0e6, 0.3, 0.0, 30.0 * kDeg, 30.0 * kDeg};
  p.surcharge = kQ;
  p.mesh = {1.0, 6.0, 5.0, 0.04, 0.8, 0.25};
  p.displacement = 0.3;
  p.increments = 30;
  const PunchResult r = run_punch(p, {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  std::printf("phi 30 circle: FE %.4f, slip line %.4f (N_q), %zu elements, %d Newton, %.2f s\n",
              r.limit_pressure / kQ, reference / kQ, r.elements, r.newton_iterations, r.seconds);
  EXPECT_NEAR(r.limit_pressure, reference, 0.05 * reference);
}

}  // namespace
}  // namespace granpen::fem

namespace granpen::fem {
namespace {

// The in-situ state (K0 stresses with surcharge and weight) is in equilibrium: before any
// settlement the punch carries exactly the surcharge, and the first small increment is elastic.
TEST(FemPunch, InitialStateCarriesTheSurcharge) {
  PunchProblem p;
  p.symmetry = Symmetry::kAxisymmetric;
  p.material = {1.0e6, 0.3, 1.0e3, 30.0 * kDeg, 0.0};
  p.surcharge = 2.0e3;
  p.unit_weight = 1.5e4;
  p.mesh = {1.0, 4.0, 3.0, 0.1, 0.8, 0.3};
  p.displacement = 1e-6;
  p.increments = 1;
  const PunchResult r = run_punch(p, {});
  ASSERT_EQ(r.curve.size(), 2U);
  EXPECT_NEAR(r.curve[0].pressure, 2.0e3, 1e-9 * 2.0e3);
  EXPECT_EQ(r.curve[0].plastic_points, 0U);
  EXPECT_EQ(r.curve[1].plastic_points, 0U);
  EXPECT_GT(r.curve[1].pressure, r.curve[0].pressure);
  EXPECT_EQ(r.fields.u_z.size(), r.nodes);
}

// The rough strip has the same Prandtl factor (the rigid wedge under a Tresca strip).
TEST(FemPunch, RoughStripTresca) {
  const PunchResult r = run_punch(tresca(Symmetry::kPlaneStrain, true), {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_TRUE(r.plateau);
  EXPECT_NEAR(r.limit_pressure / 1.0e3, 2.0 + std::numbers::pi, 0.03 * (2.0 + std::numbers::pi));
}

TEST(FemPunch, ThreePointRuleAlsoGivesShield) {
  PunchProblem p = tresca(Symmetry::kAxisymmetric, false);
  p.quadrature = 3;
  const PunchResult r = run_punch(p, {});
  std::printf("circle, 3-point rule: N_c = %.4f\n", r.limit_pressure / 1.0e3);
  EXPECT_NEAR(r.limit_pressure / 1.0e3, 5.69, 0.03 * 5.69);
}

TEST(FemPunch, RejectsBadProblems) {
  PunchProblem p = tresca(Symmetry::kAxisymmetric, false);
  p.displacement = 0.0;
  EXPECT_THROW(run_punch(p, {}), InputError);
  p = tresca(Symmetry::kAxisymmetric, false);
  p.quadrature = 4;
  EXPECT_THROW(run_punch(p, {}), InputError);
}

}  // namespace
}  // namespace granpen::fem
