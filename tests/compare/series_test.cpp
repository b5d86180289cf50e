// Ratio, difference and fit code on synthetic series with known answers.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "compare/series.hpp"
#include "core/error.hpp"
#include "core/material.hpp"
#include "core/units.hpp"

namespace granpen::compare {
namespace {

wgmalt::Layer angular_layer() {
  const Material m = load_material("angular");
  wgmalt::Layer l;
  l.friction_angle = m.friction_angle;
  l.density = m.density;
  l.packing_fraction = m.packing_fraction;
  l.gravity = kPaperGravity;
  return l;
}

// F(z) = scale * model(z) on a uniform grid from -1 mm (above the surface) to `zmax`.
Series scaled_model(const std::function<double(double)>& model, double scale, double zmax,
                    std::size_t rows) {
  Series s;
  s.label = "synthetic";
  for (std::size_t i = 0; i < rows; ++i) {
    const double z = -1e-3 + (zmax + 1e-3) * static_cast<double>(i) / static_cast<double>(rows - 1);
    s.depth.push_back(z);
    s.force.push_back(z > 0 ? scale * model(z) : 0.0);
  }
  return s;
}

TEST(Window, LastEightyPercent) {
  EXPECT_EQ(window_start(100, 0.8), 20u);
  EXPECT_EQ(window_start(10, 0.8), 2u);
  EXPECT_EQ(window_start(7, 0.8), 1u);   // ceil(5.6) = 6 rows kept
  EXPECT_EQ(window_start(5, 1.0), 0u);
  EXPECT_THROW(window_start(5, 0.0), InputError);
}

TEST(MeanSd, SampleStandardDeviation) {
  const MeanSd m = mean_sd({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_DOUBLE_EQ(m.mean, 5.0);
  EXPECT_NEAR(m.sd, std::sqrt(32.0 / 7.0), 1e-14);
  EXPECT_EQ(m.count, 8u);
}

TEST(Ratios, ExactMultipleOfTheModelGivesThatRatioWithZeroSpread) {
  const wgmalt::Cone cone{60.0 * kDegree, 42.9e-3};  // blunt: f(Theta) > 1 for ANGULAR
  const RatioInputs in = closed_form_inputs(cone, angular_layer());
  ASSERT_GT(in.f_theta, 1.5);
  const Series dry = scaled_model([&](double z) { return dry_force_eq10(in, z); }, 1.25,
                                  wgmalt::burial_depth(cone), 301);
  const MeanSd ts = d_ts(dry, in);
  EXPECT_NEAR(ts.mean, 1.25, 1e-12);
  EXPECT_NEAR(ts.sd, 0.0, 1e-12);
  const MeanSd malt = d_malt(dry, in);
  EXPECT_NEAR(malt.mean, 1.25 * in.f_theta, 1e-12);  // D_MALT = f(Theta) D_TS
  // The last 80 % of the penetrated rows (the 12 rows at z <= 0 do not count).
  const std::size_t p = penetrated(dry).size();
  EXPECT_EQ(p, 289u);
  EXPECT_EQ(ts.count, 232u);
}

TEST(Ratios, WindowExcludesTheShallowPart) {
  const wgmalt::Cone cone{30.0 * kDegree, 28.6e-3};
  const RatioInputs in = closed_form_inputs(cone, angular_layer());
  // Ratio 3 over the first 20 % of the penetrated rows, 1 afterwards: the window sees only 1.
  Series s;
  for (int i = 1; i <= 100; ++i) {
    const double z = 1e-3 * i * 0.4;
    s.depth.push_back(z);
    s.force.push_back((i <= 20 ? 3.0 : 1.0) * malt_force(in, z));
  }
  EXPECT_NEAR(d_malt(s, in).mean, 1.0, 1e-12);
  EXPECT_NEAR(d_malt(s, in, 1.0).mean, 1.4, 1e-12);  // whole series: (20*3 + 80)/100
}

TEST(Ratios, AlternatingRatioHasKnownMeanAndSd) {
  const wgmalt::Cone cone{15.0 * kDegree, 28.6e-3};
  const RatioInputs in = closed_form_inputs(cone, angular_layer());
  Series s;
  for (int i = 1; i <= 50; ++i) {
    const double z = 1e-3 * i;
    s.depth.push_back(z);
    s.force.push_back((i % 2 ? 0.9 : 1.1) * malt_force(in, z));
  }
  const MeanSd m = d_malt(s, in);  // rows 11..50: 20 of each
  EXPECT_NEAR(m.mean, 1.0, 1e-12);
  EXPECT_NEAR(m.sd, 0.1 * std::sqrt(40.0 / 39.0), 1e-12);
}

TEST(Ratios, CohesiveRatioOfTheDifferenceOfTwoSeries) {
  const wgmalt::Cone cone{45.0 * kDegree, 42.9e-3};
  const RatioInputs in = closed_form_inputs(cone, angular_layer());
  const double C = 490.0, zmax = wgmalt::burial_depth(cone);
  const Series dry = scaled_model([&](double z) { return dry_force_eq10(in, z); }, 0.8, zmax, 201);
  // The wet series on a shifted, coarser grid: F_C must come from interpolating the dry one.
  Series wet;
  for (int i = 0; i < 77; ++i) {
    const double z = 0.3e-3 + (zmax - 0.6e-3) * i / 76.0;
    wet.depth.push_back(z);
    wet.force.push_back(0.8 * dry_force_eq10(in, z) + 0.6 * cohesive_force(in, C, z));
  }
  const Series fc = difference_on_common_grid(wet, dry);
  EXPECT_EQ(fc.size(), 77u);
  // Linear interpolation of a cubic: relative error O(dz^2 / z^2) at the deep end.
  const MeanSd lb = d_lb(fc, in, C);
  EXPECT_NEAR(lb.mean, 0.6, 2e-3);
  EXPECT_LT(lb.sd, 5e-3);
  EXPECT_THROW(d_lb(fc, in, 0.0), InputError);
}

TEST(Difference, RejectsUnsortedDryAndDisjointRanges) {
  Series dry{"dry", {0.001, 0.003, 0.002}, {1, 2, 3}};
  Series wet{"wet", {0.001, 0.002}, {1, 2}};
  EXPECT_THROW(difference_on_common_grid(wet, dry), InputError);
  dry = {"dry", {0.001, 0.002}, {1, 2}};
  wet = {"wet", {0.005, 0.006}, {1, 2}};
  EXPECT_THROW(difference_on_common_grid(wet, dry), ComputeError);
}

TEST(Interpolate, LinearInsideClampedOutside) {
  const Series s{"s", {1.0, 2.0, 4.0}, {10.0, 20.0, 0.0}};
  EXPECT_DOUBLE_EQ(interpolate(s, 1.5), 15.0);
  EXPECT_DOUBLE_EQ(interpolate(s, 3.0), 10.0);
  EXPECT_DOUBLE_EQ(interpolate(s, 0.0), 10.0);
  EXPECT_DOUBLE_EQ(interpolate(s, 9.0), 0.0);
}

TEST(PowerLaw, ExactPowerLawRecovered) {
  Series s;
  for (int i = 1; i <= 60; ++i) {
    const double z = 0.5e-3 * i;
    s.depth.push_back(z);
    s.force.push_back(7.0e4 * std::pow(z, 2.7));
  }
  const PowerLawFit f = fit_power_law(s);
  EXPECT_NEAR(f.exponent, 2.7, 1e-12);
  EXPECT_NEAR(f.prefactor, 7.0e4, 1e-6 * 7.0e4);
  EXPECT_LT(f.exponent_se, 1e-10);
  EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  EXPECT_EQ(f.points, 48u);
}

TEST(PowerLaw, StandardErrorMatchesTheClosedFormForAKnownResidual) {
  // ln F = 3 ln z + eps_i with eps = +-d alternating on a symmetric set of ln z: the slope is
  // unbiased only if sum((x - xm) eps) = 0; use pairs at equal x so it is exactly 3.
  Series s;
  const double d = 0.05;
  for (int i = 1; i <= 20; ++i) {
    const double z = 1e-3 * i;
    for (double e : {d, -d}) {
      s.depth.push_back(z);
      s.force.push_back(std::pow(z, 3.0) * std::exp(e));
    }
  }
  const PowerLawFit f = fit_power_law(s, 1.0);
  EXPECT_NEAR(f.exponent, 3.0, 1e-12);
  double sxx = 0.0, xm = 0.0;
  for (int i = 1; i <= 20; ++i) xm += std::log(1e-3 * i) / 20.0;
  for (int i = 1; i <= 20; ++i) sxx += 2.0 * std::pow(std::log(1e-3 * i) - xm, 2);
  const double s2 = 40.0 * d * d / 38.0;  // residual variance, n - 2 = 38
  EXPECT_NEAR(f.exponent_se, std::sqrt(s2 / sxx), 1e-12);
}

TEST(PowerLaw, SkipsNonPositiveForcesAndNeedsThreePoints) {
  Series s{"s", {0.001, 0.002, 0.003, 0.004}, {-1.0, 0.0, 2.0, 3.0}};
  EXPECT_THROW(fit_power_law(s, 1.0), ComputeError);
  s.depth.push_back(0.005);
  s.force.push_back(4.0);
  EXPECT_EQ(fit_power_law(s, 1.0).points, 3u);
}

TEST(Ratios, NoPenetratedRowsIsAComputeError) {
  const wgmalt::Cone cone{30.0 * kDegree, 28.6e-3};
  const RatioInputs in = closed_form_inputs(cone, angular_layer());
  const Series above{"above", {-0.002, -0.001, 0.0}, {0, 0, 0}};
  EXPECT_THROW(d_malt(above, in), ComputeError);
}

}  // namespace
}  // namespace granpen::compare
