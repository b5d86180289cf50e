// Rough flat strip: the rigid trapped zone under the base is bounded by the curved last fan ray,
// a beta-line from the edge whose fan angle psi_F is found so that it meets the centreline with
// psi = pi/2 (docs/theory/slip-line.md section 3). Known answers: weightless = smooth (Prandtl,
// Reissner, with psi_F = pi/2); with weight the net converges at second order and carries more
// than the smooth base; N_gamma moves from the straight wedge's 25.0 towards Martin's value.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/units.hpp"
#include "slipline/slipline.hpp"
#include "closedform/wg_malt.hpp"

namespace sl = granpen::slipline;
using granpen::kDegree;

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

sl::Problem strip(sl::Base base, double phi_deg, double q, double gamma, std::size_t n) {
  sl::Problem p;
  p.geometry = sl::Geometry::kStrip;
  p.base = base;
  p.phi = phi_deg * kDegree;
  p.surcharge = q;
  p.unit_weight = gamma;
  p.radius = 1.0;
  p.n = n;
  return p;
}

}  // namespace

// Weightless: the curved construction returns Prandtl's straight wedge (psi_F = pi/2) and
// Reissner's N_q, equal to the smooth base.
TEST(SlipLineRoughStrip, WeightlessIsPrandtlWedge) {
  const auto s = sl::solve(strip(sl::Base::kRough, 30.0, 1000.0, 0.0, 24));
  EXPECT_TRUE(s.curved_trapped_zone);
  EXPECT_NEAR(s.fan_angle, kHalfPi, 1e-12);
  EXPECT_NEAR(s.average_pressure / 1000.0, granpen::wgmalt::reissner_nq(30.0 * kDegree), 1e-6);
  // The boundary is straight, of half-angle mu, and meets the axis at depth b cot(mu).
  const double mu = std::numbers::pi / 4.0 - 15.0 * kDegree;
  EXPECT_NEAR(s.wall.back().r, 0.0, 1e-9);
  EXPECT_NEAR(s.wall.back().z, 1.0 / std::tan(mu), 1e-9);
}

// With weight (lambda = q / (gamma B) = 0.5): psi_F opens beyond pi/2, the boundary meets the
// axis at psi = pi/2, the net converges at second order, and the rough base carries more.
TEST(SlipLineRoughStrip, WithWeightSecondOrderAndAboveSmooth) {
  const auto p = strip(sl::Base::kRough, 30.0, 1.0, 0.5, 16);
  const auto cv = sl::convergence(p);
  EXPECT_GT(cv.observed_order, 1.6);
  EXPECT_LT(cv.observed_order, 2.4);
  EXPECT_FALSE(cv.folded);
  const auto s = sl::solve(p);
  EXPECT_GT(s.fan_angle, kHalfPi + 10.0 * kDegree);
  EXPECT_LT(s.fan_angle, std::numbers::pi - (std::numbers::pi / 4.0 - 15.0 * kDegree));
  const auto& axis = s.nodes[s.wall_nodes.back()];
  EXPECT_NEAR(axis.r, 0.0, 1e-9);
  EXPECT_NEAR(axis.psi, kHalfPi, 1e-7);
  EXPECT_GT(s.rigid_zone_weight, 0.0);
  const auto smooth = sl::solve(strip(sl::Base::kSmooth, 30.0, 1.0, 0.5, 16));
  EXPECT_GT(s.average_pressure, 1.2 * smooth.average_pressure);
}

// Self-weight N_gamma, rough strip, phi = 30 deg. Martin (2005) gives about 14.75 (as recalled,
// not re-checked); the straight trapped wedge gave 25.0. The curved zone exists only for
// lambda >~ 0.08 here, so N_gamma(lambda = 0.4, 0.2, 0.1) is extrapolated: 16.17 at n = 100,
// +9.6 %: the extrapolation from lambda >= 0.1 is the weak step (slip-line.md section 5).
TEST(SlipLineRoughStrip, SelfWeightNgamma) {
  auto p = strip(sl::Base::kRough, 30.0, 0.0, 1.0, 25);
  const auto sw = sl::self_weight_n_gamma(p);
  EXPECT_NEAR(sw.lambda[2], 0.1, 1e-12);
  EXPECT_GT(sw.N_gamma[0], sw.N_gamma[1]);
  EXPECT_GT(sw.N_gamma[1], sw.N_gamma[2]);
  EXPECT_NEAR(sw.N_gamma[2], 18.01, 0.05);  // lambda = 0.1 (n = 100: 18.013)
  EXPECT_GT(sw.extrapolated, 14.75);
  EXPECT_LT(sw.extrapolated, 14.75 * 1.12);
  EXPECT_FALSE(sw.folded);
}
