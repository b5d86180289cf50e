// The harness driving the DEM engine: one packed layer shared by the dry and wet runs of every
// cone, finished runs reused when their inputs are unchanged, rerun when they change.
#include <filesystem>

#include <gtest/gtest.h>

#include "compare/harness.hpp"
#include "compare/study.hpp"
#include "core/error.hpp"

namespace granpen::compare {
namespace {

const std::filesystem::path kTinyCase =
    std::filesystem::path(GRANPEN_SOURCE_DIR) / "cases/study/tiny_dem.toml";

std::string study_text(const std::string& wet_cohesion) {
  return "[study]\nname = \"tiny\"\nslipline_n = 20\n"
         "[cases.t30]\nmaterial = \"spherical\"\nhalf_angle = \"30 deg\"\nradius = \"5 mm\"\n"
         "cohesion = [\"0 Pa\", \"" + wet_cohesion + "\"]\ndem_case = \"" + kTinyCase.string() + "\"\n"
         "stop_depth = \"2 mm\"\n"
         "[cases.t60]\nmaterial = \"spherical\"\nhalf_angle = \"60 deg\"\nradius = \"5 mm\"\n"
         "cohesion = [\"0 Pa\", \"" + wet_cohesion + "\"]\ndem_case = \"" + kTinyCase.string() + "\"\n"
         "stop_depth = \"2 mm\"\n";
}

TEST(DemStudy, SharesTheLayerAndReusesFinishedRuns) {
  const auto dir = std::filesystem::temp_directory_path() / "granpen_compare_dem_study";
  std::filesystem::remove_all(dir);
  HarnessControl ctl;
  ctl.out_dir = dir;
  ctl.threads = 1;
  const Study s = parse_study(study_text("400 Pa"), "tiny.toml", dir);
  const StudyResult first = run_study(s, ctl);
  EXPECT_EQ(first.layers_packed, 1u);  // one layer for both cones, dry and wet
  EXPECT_EQ(first.layers_reused, 3u);
  EXPECT_EQ(first.dem_runs, 4u);
  EXPECT_EQ(first.dem_reused, 0u);
  ASSERT_EQ(first.cases.size(), 2u);
  for (const auto& c : first.cases) {
    ASSERT_EQ(c.runs.size(), 2u);
    for (const auto& r : c.runs) {
      EXPECT_GT(r.force.size(), 5u) << r.origin;
      EXPECT_NEAR(r.force.depth.back(), 2.0e-3, 0.1e-3);  // the study's stop depth, not the case's 3 mm
      EXPECT_FALSE(r.reused);
    }
  }

  const StudyResult again = run_study(s, ctl);
  EXPECT_EQ(again.layers_packed, 0u);
  EXPECT_EQ(again.dem_runs, 0u);
  EXPECT_EQ(again.dem_reused, 4u);
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      EXPECT_EQ(again.cases[i].runs[j].force.force, first.cases[i].runs[j].force.force);

  // A new wet C reruns only the wet runs; the dry ones and the layer stay.
  const Study changed = parse_study(study_text("96 Pa"), "tiny.toml", dir);
  const StudyResult third = run_study(changed, ctl);
  EXPECT_EQ(third.layers_packed, 0u);
  EXPECT_EQ(third.dem_runs, 2u);
  EXPECT_EQ(third.dem_reused, 2u);
  std::filesystem::remove_all(dir);
}

// A stop request during the packing leaves only the pack's checkpoint: the study stops with an
// error and the next run packs the layer again instead of taking it as done.
TEST(DemStudy, InterruptedPackingIsNotTakenAsALayer) {
  const auto dir = std::filesystem::temp_directory_path() / "granpen_compare_dem_stopped_pack";
  std::filesystem::remove_all(dir);
  const std::string text = "[study]\nname = \"stop\"\nslipline_n = 20\n"
                           "[cases.t30]\nmaterial = \"spherical\"\nhalf_angle = \"30 deg\"\n"
                           "radius = \"5 mm\"\ncohesion = [\"0 Pa\"]\ndem_case = \"" +
                           kTinyCase.string() + "\"\nstop_depth = \"1 mm\"\n";
  const Study s = parse_study(text, "stop.toml", dir);
  HarnessControl ctl;
  ctl.out_dir = dir;
  ctl.threads = 1;
  ctl.stop_requested = [] { return true; };
  EXPECT_THROW(run_study(s, ctl), ComputeError);
  ctl.stop_requested = nullptr;
  const StudyResult r = run_study(s, ctl);
  EXPECT_EQ(r.layers_packed, 1u);
  EXPECT_EQ(r.layers_reused, 0u);
  EXPECT_EQ(r.dem_runs, 1u);
  std::filesystem::remove_all(dir);
}

TEST(DemStudy, MaterialMismatchIsAnInputError) {
  const std::string text = "[cases.x]\nmaterial = \"angular\"\nhalf_angle = \"30 deg\"\nradius = \"5 mm\"\n"
                           "cohesion = [\"0 Pa\"]\ndem_case = \"" + kTinyCase.string() + "\"\n";
  HarnessControl ctl;
  ctl.out_dir = std::filesystem::temp_directory_path() / "granpen_compare_dem_mismatch";
  EXPECT_THROW(run_study(parse_study(text, "m.toml", "/tmp"), ctl), InputError);
}

}  // namespace
}  // namespace granpen::compare
