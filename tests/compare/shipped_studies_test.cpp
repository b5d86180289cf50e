// Every study shipped in cases/study/ parses, and every DEM case it names loads: a typo in a
// shipped file fails here instead of in a user's hour-long run.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "compare/study.hpp"
#include "dem/case.hpp"

namespace granpen::compare {
namespace {

const std::filesystem::path kStudies = std::filesystem::path(GRANPEN_SOURCE_DIR) / "cases/study";

bool is_study(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str().find("[cases.") != std::string::npos;  // DEM case files have no [cases.*]
}

TEST(ShippedStudies, ParseAndTheirDemCasesLoad) {
  std::size_t studies = 0, dem_cases = 0;
  for (const auto& e : std::filesystem::directory_iterator(kStudies)) {
    if (e.path().extension() != ".toml" || !is_study(e.path())) continue;
    SCOPED_TRACE(e.path().string());
    Study s;
    ASSERT_NO_THROW(s = load_study(e.path()));
    EXPECT_FALSE(s.cases.empty());
    ++studies;
    for (const auto& c : s.cases) {
      ASSERT_FALSE(c.cohesion.empty()) << c.name;
      EXPECT_EQ(c.cohesion.front(), 0.0) << c.name;
      if (!c.dem_case) continue;
      EXPECT_NO_THROW((void)dem::load_case(*c.dem_case)) << c.name << ": " << c.dem_case->string();
      ++dem_cases;
    }
  }
  EXPECT_GE(studies, 8u);
  EXPECT_GE(dem_cases, 40u);
}

TEST(ShippedStudies, CalibrationCaseIsThePapersCalibrationCone) {
  const Study s = load_study(kStudies / "calibration.toml");
  ASSERT_EQ(s.cases.size(), 2u);
  for (const auto& c : s.cases) {
    EXPECT_NEAR(c.cone.half_angle, 15.0 * 3.14159265358979323846 / 180.0, 1e-12);
    EXPECT_NEAR(c.cone.radius, 28.6e-3, 1e-12);
    ASSERT_TRUE(c.dem_case);
    const dem::DemCase d = dem::load_case(*c.dem_case);
    EXPECT_NEAR(d.box.width_x, 0.200, 1e-12);
    EXPECT_NEAR(d.box.layer_height, 0.180, 1e-12);
  }
  for (const auto& c : s.cases) {  // Table 1: C of 5 % water
    const double c_wet = c.name == "spherical_t15" ? 400.0 : c.name == "angular_t15" ? 2100.0 : -1.0;
    EXPECT_NEAR(c.cohesion.back(), c_wet, 1e-9) << c.name;
  }
}

}  // namespace
}  // namespace granpen::compare
