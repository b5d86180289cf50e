// A grain in the cone's start position: refused before the run in one line naming the grain,
// its overlap and the gap that clears it; a run that does diverge with a grain inside the cone
// names that cause, not the time step.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "dem/cone.hpp"
#include "dem/cone_start.hpp"
#include "dem/system.hpp"
#include "dem/workflow.hpp"

namespace granpen::dem {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const ConeGeometry kCone{30.0 * std::numbers::pi / 180.0, 6.0e-3, 0.0};
constexpr double kBox = 30.0e-3;

Particles grains(std::initializer_list<Vec3> at, double r) {
  Particles p;
  std::int64_t id = 1;
  for (const Vec3& v : at) p.add(id++, r, 1.0e-5, v);
  return p;
}

TEST(ConeStart, ClearWhenEveryGrainIsBelowTheTip) {
  const Vec3 tip{15e-3, 15e-3, 14e-3};
  const Particles p = grains({{15e-3, 15e-3, 12.4e-3}, {20e-3, 15e-3, 13e-3}}, 1.5e-3);
  EXPECT_FALSE(deepest_cone_overlap(p, kCone, tip, kBox, kBox));
  EXPECT_EQ(clearing_rise(p, kCone, tip, kBox, kBox), 0.0);
  EXPECT_NO_THROW(require_clear_cone_start(p, kCone, tip, kBox, kBox, 0.5e-3, 13.5e-3, "c.toml", "at the start"));
}

TEST(ConeStart, NamesTheGrainTheOverlapAndAGapThatClearsIt) {
  // Grain 2 stands 1.5 mm above the tip, 1 mm off the axis: inside the cone.
  const double surface = 13.5e-3, gap = 0.5e-3;
  const Vec3 tip{15e-3, 15e-3, surface + gap};
  const Particles p = grains({{15e-3, 15e-3, 12e-3}, {16e-3, 15e-3, tip.z + 1.5e-3}}, 1.5e-3);
  const auto hit = deepest_cone_overlap(p, kCone, tip, kBox, kBox);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->index, 1u);
  EXPECT_GT(hit->overlap, 1.0e-3);
  try {
    require_clear_cone_start(p, kCone, tip, kBox, kBox, gap, surface, "small.toml", "at the start");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_THAT(m, HasSubstr("overlaps grain id 2 (radius 1.5 mm"));
    EXPECT_THAT(m, HasSubstr("cone.gap = 0.5 mm"));
    EXPECT_THAT(m, HasSubstr("start the cone higher: set [cone] gap = \""));
    EXPECT_THAT(m, HasSubstr("in small.toml"));
    EXPECT_THAT(m, Not(HasSubstr("time step")));
    // The suggested gap clears every grain.
    const std::size_t at = m.find("gap = \"") + 7;
    const double suggested = std::stod(m.substr(at)) * 1e-3;
    EXPECT_GT(suggested, gap);
    EXPECT_FALSE(deepest_cone_overlap(p, kCone, {tip.x, tip.y, surface + suggested}, kBox, kBox));
  }
}

TEST(ConeStart, SeesGrainsAcrossThePeriodicBoundary) {
  // A cone at the box edge and a grain just across it (its image lies inside the cone).
  const Vec3 tip{0.2e-3, 15e-3, 10e-3};
  const Particles p = grains({{kBox - 0.3e-3, 15e-3, 11.5e-3}}, 1.5e-3);
  EXPECT_TRUE(deepest_cone_overlap(p, kCone, tip, kBox, kBox));
}

TEST(ConeStart, DivergenceWithAGrainInsideTheConeNamesTheOverlap) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/small.toml");
  const double r = 0.5 * c.particles.min_diameter();
  const Vec3 tip{15e-3, 15e-3, 5e-3};
  // a grain with its centre on the cone's axis 2 mm above the tip: deep inside the cone
  System sys(system_config(c, 1), material_model(c), grains({{15e-3, 15e-3, 7e-3}}, r));
  ConeState cs;
  cs.geometry = ConeGeometry{c.cone.half_angle, c.cone.radius, c.cone.shaft_length};
  cs.tip = tip;
  sys.set_cone(cs);
  try {
    for (int k = 0; k < 10; ++k) sys.step();
    FAIL() << "no divergence";
  } catch (const ComputeError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("the grain overlaps the cone by"));
    EXPECT_THAT(std::string(e.what()), Not(HasSubstr("time step")));
  }
}

}  // namespace
}  // namespace granpen::dem
