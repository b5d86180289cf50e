// DEM case files: defaults, overrides, unit conversion, rejected keys, docs coverage.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/case.hpp"

namespace granpen::dem {
namespace {

constexpr const char* kMinimal = R"(
material = "spherical"
[box]
width_x = "30 mm"
layer_height = "12 mm"
[cone]
half_angle = "30 deg"
radius = "6 mm"
)";

// The minimal case plus `extra` (built with append: GCC 12 warns falsely on literal + string).
std::string with(const char* extra) {
  std::string s(kMinimal);
  s.append(extra);
  return s;
}

TEST(DemCase, DefaultsComeFromTheMaterial) {
  const DemCase c = parse_case(kMinimal, "min.toml", ".");
  EXPECT_DOUBLE_EQ(c.contact.youngs_modulus, 1.0e8);
  EXPECT_DOUBLE_EQ(c.contact.friction_pp, 0.31);
  EXPECT_DOUBLE_EQ(c.contact.friction_floor, 0.31);
  EXPECT_DOUBLE_EQ(c.contact.friction_cone, 0.27);
  EXPECT_DOUBLE_EQ(c.cone.friction, 0.27);
  EXPECT_DOUBLE_EQ(c.contact.chi, 0.04);
  EXPECT_NEAR(c.contact.epsd3_mu_r, 0.021, 1e-12);
  EXPECT_EQ(c.contact.rolling, RollingModel::kJiang);
  EXPECT_DOUBLE_EQ(c.run.timestep, 4.0e-6);
  EXPECT_DOUBLE_EQ(c.box.width_y, 0.030);
  EXPECT_NEAR(c.cone.half_angle, 30.0 * kDegree, 1e-15);
  EXPECT_NEAR(c.cone.final_depth(), 0.006 / std::tan(30.0 * kDegree), 1e-15);
  EXPECT_NEAR(c.particles.mean_diameter(), 2.0e-3, 1e-15);
  EXPECT_NEAR(c.run.skin, 0.5e-3, 1e-15);
  // 4e-6 s is 0.13 T_R for 1.7 mm SPHERICAL grains: outside 0.2-0.4, a warning.
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("T_R"), std::string::npos);
}

TEST(DemCase, RayleighTimeOfThePaper) {
  // Section 2.2: "T_R ~ 3.0e-5 s" for d = 2 mm (SPHERICAL E = 0.1 GPa, rho 2500, nu 0.25);
  // the formula gives 2.71e-5 s. The shared LIGGGHTS benchmark quotes 2.76e-5 s for d = 2.04 mm.
  EXPECT_NEAR(rayleigh_time(2.0e-3, 2500.0, 1.0e8, 0.25), 3.0e-5, 0.1 * 3.0e-5);
  EXPECT_NEAR(rayleigh_time(2.04e-3, 2500.0, 1.0e8, 0.25), 2.76e-5, 0.005e-5);
}

TEST(DemCase, OverridesAndScale) {
  const std::string text = with(R"(
[contact]
friction_pp = 0.5
cohesion = "49 Pa"
rolling_model = "epsd3"
[particles]
diameter_scale = 2
[run]
rayleigh_fraction = 0.3
)");
  const DemCase c = parse_case(text, "o.toml", ".");
  EXPECT_DOUBLE_EQ(c.contact.friction_pp, 0.5);
  EXPECT_DOUBLE_EQ(c.contact.friction_floor, 0.5);
  EXPECT_DOUBLE_EQ(c.contact.cohesion, 49.0);
  EXPECT_EQ(c.contact.rolling, RollingModel::kEpsd3);
  EXPECT_NEAR(c.particles.min_diameter(), 3.4e-3, 1e-15);
  EXPECT_NEAR(c.run.rayleigh_fraction, 0.3, 1e-12);
  EXPECT_TRUE(c.warnings.empty());
}

TEST(DemCase, RejectsUnknownKeyWithSuggestion) {
  const std::string text = with("[run]\ntimestp = 1e-6\n");
  try {
    (void)parse_case(text, "bad.toml", ".");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'run.timestp'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'timestep'"), std::string::npos) << e.what();
  }
}

TEST(DemCase, RangeErrorNamesTheParameter) {
  const std::string text = R"(
material = "spherical"
[box]
width_x = "30 mm"
layer_height = "12 mm"
[cone]
half_angle = "95 deg"
radius = "6 mm"
)";
  try {
    (void)parse_case(text, "bad.toml", ".");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cone half-angle Theta"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("95 deg"), std::string::npos) << e.what();
  }
}

TEST(DemCase, RejectsBadModelNameAndMismatchedLists) {
  EXPECT_THROW(parse_case(with("[contact]\nrolling_model = \"epsd2\"\n"), "b", "."),
               InputError);
  EXPECT_THROW(parse_case(with("[particles]\nmix_ratio = [1, 1]\n"), "b", "."),
               InputError);
}

TEST(DemCase, ShippedCasesParse) {
  for (const char* name : {"small", "liggghts_bench", "liggghts_bench_jiang"}) {
    const DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/" + name + ".toml");
    EXPECT_EQ(c.name, name);
  }
}

TEST(DemCase, EveryKeyIsDocumented) {
  std::ifstream in(std::string(GRANPEN_SOURCE_DIR) + "/docs/dem-case.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& [section, specs] : case_schema()) {
    std::string heading = "`[";
    heading.append(section).append("]`");
    EXPECT_NE(doc.find(heading), std::string::npos) << section;
    for (const auto& s : specs) {
      std::string key = "`";
      key.append(s.key).append("`");
      EXPECT_NE(doc.find(key), std::string::npos) << section << "." << s.key;
    }
  }
}

}  // namespace
}  // namespace granpen::dem
