// Random insertion (grid sites): non-overlapping, in the box, the size mix, deterministic,
// dense (0.33 solid fraction, where rejection sampling needed ~1e5 tries per grain), exactly
// the number of grains asked for, and a clear error beyond the grid's capacity.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "dem/case.hpp"
#include "dem/workflow.hpp"

namespace granpen::dem {
namespace {

TEST(Insertion, DenseCloudWithoutOverlapInTheBox) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/liggghts_bench.toml");
  constexpr double kW = 12 * 2.76e-3;  // 12 x 12 x 15 sites of the largest diameter
  c.box.width_x = c.box.width_y = kW;
  const double h = 15 * 2.76e-3;
  double vol = 0.0;
  const Particles p = random_insertion(c, 2100, h, 99);
  ASSERT_EQ(p.size(), 2100U);
  std::map<double, int> sizes;
  for (std::size_t i = 0; i < p.size(); ++i) {
    vol += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
    ++sizes[p.radius[i]];
    EXPECT_GE(p.z[i], p.radius[i]);
    EXPECT_LE(p.z[i], h - p.radius[i]);
    EXPECT_GE(p.x[i], 0.0);
    EXPECT_LT(p.x[i], kW);
  }
  const double fraction = vol / (kW * kW * h);
  EXPECT_GT(fraction, 0.33);  // rejection sampling crawled here
  ASSERT_EQ(sizes.size(), 3U);
  EXPECT_EQ(sizes.begin()->second, 525);  // 1:2:1
  EXPECT_EQ(std::next(sizes.begin())->second, 1050);
  std::size_t overlaps = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      dx -= kW * std::round(dx / kW);  // periodic images
      dy -= kW * std::round(dy / kW);
      const double dz = p.z[i] - p.z[j], rs = p.radius[i] + p.radius[j];
      // largest grains in neighbouring sites may touch exactly: allow rounding only
      if (dx * dx + dy * dy + dz * dz < rs * rs * (1.0 - 1e-12)) ++overlaps;
    }
  EXPECT_EQ(overlaps, 0U);
  const Particles q = random_insertion(c, 2100, h, 99);
  EXPECT_EQ(q.x, p.x);
  const Particles other = random_insertion(c, 2100, h, 100);
  EXPECT_NE(other.x, p.x);
}

// The size mix is sampled with cumulative rounding: a count that the ratio does not divide
// still gives exactly that many grains (559 of 1:2:1 is 140 + 279 + 140, where rounding each
// class alone gave 560).
TEST(Insertion, ExactlyTheCountAskedForInTheMixRatio) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/liggghts_bench.toml");
  c.box.width_x = c.box.width_y = 0.040;
  for (std::size_t count : {559U, 561U, 3U, 1U}) {
    const Particles p = random_insertion(c, count, 0.040, 5);
    ASSERT_EQ(p.size(), count);
    std::map<double, std::size_t> sizes;
    for (std::size_t i = 0; i < p.size(); ++i) ++sizes[p.radius[i]];
    std::size_t middle = 0;
    for (const auto& [r, n] : sizes)
      if (std::abs(r - 1.2e-3) < 1e-9) middle = n;
    EXPECT_NEAR(static_cast<double>(middle), 0.5 * static_cast<double>(count), 0.5 + 1e-9) << count;
  }
}

TEST(Insertion, TooManyGrainsIsAnInputError) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/liggghts_bench.toml");
  c.box.width_x = c.box.width_y = 0.030;
  try {
    (void)random_insertion(c, 10000, 0.040, 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace granpen::dem
