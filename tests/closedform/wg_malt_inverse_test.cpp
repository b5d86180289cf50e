// The inverse fit: exact round trip on noiseless curves, calibrated intervals under noise, and
// clear refusals when a curve cannot determine phi and C'.
#include "closedform/wg_malt_inverse.hpp"

#include <cmath>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"

namespace granpen::wgmalt {
namespace {

using ::testing::HasSubstr;

struct Curve { std::vector<double> z, F; };

Curve synthetic(const Cone& cone, Layer layer, std::size_t n, double noise, unsigned seed,
                double z_from_fraction = 0.05) {
  const Coefficients k = coefficients(cone, layer);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Curve c;
  const double h = burial_depth(cone);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = h * (z_from_fraction + (1.0 - z_from_fraction) * static_cast<double>(i) /
                                                static_cast<double>(n - 1));
    const double F = forces(k, layer, penetration(cone, z)).F_wet;
    c.z.push_back(z);
    c.F.push_back(F * (1.0 + noise * gauss(rng)));
  }
  return c;
}

TEST(Inverse, NoiselessRoundTrip) {
  const struct { double theta_deg, R, phi_deg, C; } cases[] = {
      {30, 28.6e-3, 30, 2100}, {15, 28.6e-3, 21, 9.6}, {60, 42.9e-3, 30, 490},
      {75, 42.9e-3, 21, 400},  {45, 42.9e-3, 25, 49},  {30, 28.6e-3, 40, 5000}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.theta_deg);
    const Cone cone{c.theta_deg * kDegree, c.R};
    const Layer truth{c.phi_deg * kDegree, 2500, 0.6, c.C, 9.8};
    const Curve curve = synthetic(cone, truth, 40, 0.0, 1);
    for (auto w : {Weighting::kRelative, Weighting::kUniform}) {
      InverseOptions opt;
      opt.weighting = w;
      const InverseResult r = invert(cone, truth, curve.z, curve.F, opt);
      EXPECT_NEAR(r.phi, truth.friction_angle, 1e-6 * truth.friction_angle);
      EXPECT_NEAR(r.cohesion, truth.cohesion, 1e-6 * truth.cohesion);
      EXPECT_LT(r.rms_residual_N, 1e-9 * curve.F.back());
    }
  }
}

TEST(Inverse, DryCurveGivesZeroCohesion) {
  const Cone cone{30 * kDegree, 28.6e-3};
  const Layer truth{21 * kDegree, 2500, 0.6, 0.0, 9.8};
  const Curve curve = synthetic(cone, truth, 30, 0.0, 1);
  const InverseResult r = invert(cone, truth, curve.z, curve.F);
  EXPECT_NEAR(r.phi, truth.friction_angle, 1e-6 * truth.friction_angle);
  EXPECT_NEAR(r.cohesion, 0.0, 1e-6);
}

TEST(Inverse, FivePercentNoiseIntervalsCoverTheTruth) {
  const Cone cone{60 * kDegree, 42.9e-3};
  const Layer truth{30 * kDegree, 2500, 0.6, 490, 9.8};
  int phi_inside = 0, c_inside = 0;
  constexpr int kSeeds = 60;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const Curve curve = synthetic(cone, truth, 50, 0.05, static_cast<unsigned>(seed));
    const InverseResult r = invert(cone, truth, curve.z, curve.F);
    phi_inside += (r.phi_lo <= truth.friction_angle && truth.friction_angle <= r.phi_hi);
    c_inside += (r.cohesion_lo <= truth.cohesion && truth.cohesion <= r.cohesion_hi);
    EXPECT_GT(r.phi_hi, r.phi_lo);
    EXPECT_NEAR(r.rms_residual, 0.05, 0.02);  // the weighted residual estimates the noise level
  }
  // 95 % intervals: over 60 realisations at least 51 (85 %) must cover the truth, and the
  // intervals must not be uselessly wide (checked above through the residual and below).
  EXPECT_GE(phi_inside, 51);
  EXPECT_GE(c_inside, 51);
  const Curve one = synthetic(cone, truth, 50, 0.05, 7);
  const InverseResult r = invert(cone, truth, one.z, one.F);
  EXPECT_LT(r.phi_hi - r.phi_lo, 2.0 * kDegree);
  EXPECT_LT(r.cohesion_hi - r.cohesion_lo, 0.5 * truth.cohesion);
}

TEST(Inverse, RefusesUndeterminedCurves) {
  const Cone cone{30 * kDegree, 28.6e-3};
  const Layer layer{30 * kDegree, 2500, 0.6, 0, 9.8};
  auto expect_refusal = [&](const std::vector<double>& z, const std::vector<double>& F,
                            const std::string& text) {
    try {
      invert(cone, layer, z, F);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(text));
    }
  };
  expect_refusal({0.01, 0.02, 0.03}, {1, 2, 3}, "at least 4");
  expect_refusal({0.0, -0.01, 0.01, 0.02, 0.03}, {0, 0, 1, 2, 3}, "at least 4");
  expect_refusal({0.010, 0.011, 0.012, 0.013, 0.014}, {1, 1.2, 1.4, 1.6, 1.9}, "too short");
  // A force that grows like z^2 but falls off: negative volume term.
  std::vector<double> z, F;
  for (int i = 1; i <= 10; ++i) {
    z.push_back(0.004 * i);
    F.push_back(100 * z.back() * z.back() - 1000 * std::pow(z.back(), 3));
  }
  expect_refusal(z, F, "friction (volume) term");
  expect_refusal({0.01, 0.02}, {1.0}, "depths but");
}

}  // namespace
}  // namespace granpen::wgmalt
