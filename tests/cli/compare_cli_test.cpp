// `granpen compare` as a user meets it, on a study whose references are CSV files (fast):
// outputs, the ratios of synthetic references, one-line errors and exit codes.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"

namespace granpen::test {
namespace {

using ::testing::HasSubstr;

// F_dry = 2 (Eq. 10 for SPHERICAL, Theta = 30 deg, R = 12 mm: f = 1, K_phi psi rho g pi/3 tan^2)
// and F_wet = F_dry + 0.5 K_c C S_p, written in the shared benchmark's z_p_mm format.
void write_references(const std::filesystem::path& dir) {
  const double kphi = 11.694130, kc = 27.859160;  // `granpen model`, phi = 21 deg
  const double t2 = 1.0 / 3.0, rho_psi_g = 2500.0 * 0.6 * 9.8, C = 96.0, pi = 3.14159265358979;
  std::ofstream dry(dir / "dry.csv"), wet(dir / "wet.csv");
  dry << "step,z_p_mm,F_z_N\n";
  wet << "# z in mm, force in N\nz_p_mm,F_z_N\n";
  for (int i = 0; i <= 100; ++i) {
    const double z = 0.2e-3 * i;  // up to 20 mm < burial depth 20.78 mm
    const double fd = 2.0 * kphi * rho_psi_g * pi * z * z * z * t2 / 3.0;
    const double fc = 0.5 * kc * C * pi * z * z * t2;
    dry << i << "," << z * 1e3 << "," << fd << "\n";
    wet << z * 1e3 << "," << fd + fc << "\n";
  }
}

const char* kStudy = R"([study]
name = "csv"
slipline_n = 20
[cases.s30]
material = "spherical"
half_angle = "30 deg"
radius = "12 mm"
cohesion = ["0 Pa", "96 Pa"]
reference = ["dry.csv", "wet.csv"]
)";

TEST(CompareCli, CsvReferencesGiveTheirRatiosAndAReport) {
  const auto dir = scratch_dir("compare_ok");
  write_references(dir);
  std::ofstream(dir / "study.toml") << kStudy;
  const auto r = run_granpen("compare study.toml --out-dir out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("report: out/report.html"));
  const auto j = nlohmann::json::parse(read_text_file(dir / "out/study.json"));
  EXPECT_NEAR(j["cases"][0]["D_TS"]["mean"].get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(j["cases"][0]["D_MALT"]["mean"].get<double>(), 2.0, 1e-4);
  EXPECT_NEAR(j["cases"][0]["runs"][1]["D_LB"]["mean"].get<double>(), 0.5, 1e-4);
  EXPECT_NEAR(j["cases"][0]["runs"][0]["fit"]["exponent"].get<double>(), 3.0, 1e-6);
  EXPECT_NEAR(j["cases"][0]["runs"][1]["fit_F_C"]["exponent"].get<double>(), 2.0, 1e-6);
  for (const char* f : {"report.html", "summary.md", "results.csv", "coefficients.csv",
                        "series/s30_C96_F_C.csv", "plots/fig4_SPHERICAL.svg", "plots/fig9_SPHERICAL.svg"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
}

TEST(CompareCli, MalformedReferenceIsOneLineNamingFileAndLine) {
  const auto dir = scratch_dir("compare_bad_csv");
  write_references(dir);
  std::ofstream(dir / "wet.csv", std::ios::app) << "20.2,oops\n";
  std::ofstream(dir / "study.toml") << kStudy;
  const auto r = run_granpen("compare study.toml --out-dir out --quiet", dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("wet.csv:104"));
  EXPECT_EQ(line_count(r.output), 1u) << r.output;  // --quiet: the error line only
  EXPECT_THAT(r.output, ::testing::StartsWith("granpen compare: error: ")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out/report.html"));
}

// `granpen COMMAND STUDY` (compare or run) on a study with a missing reference file, then on one
// with a missing DEM case file: one line naming the file and its case, exit 3, and no output
// folder at all (both commands check the study's files before they create it).
void expect_missing_inputs_refused(const std::string& command, const std::string& name) {
  const auto dir = scratch_dir(name);
  write_references(dir);
  std::string study = kStudy;
  study.replace(study.find("wet.csv"), 7, "gone.csv");
  std::ofstream(dir / "study.toml") << study;
  std::ofstream(dir / "dem.toml") << "[study]\nname = \"d\"\n[cases.a]\nmaterial = \"angular\"\n"
                                     "half_angle = \"30 deg\"\nradius = \"12 mm\"\n"
                                     "cohesion = [\"0 Pa\"]\ndem_case = \"nowhere.toml\"\n";
  for (const auto& [file, expected] :
       {std::pair{"study.toml", "gone.csv' (reference of case s30 in study.toml)"},
        std::pair{"dem.toml", "nowhere.toml' (dem_case of case a in dem.toml)"}}) {
    const auto r = run_granpen(command + " " + file + " --out-dir out", dir);
    EXPECT_EQ(r.exit_code, 3) << command << " " << file << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(expected));
    EXPECT_EQ(line_count(r.output), 1u) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << command << " " << file;
  }
}

// compare used to create its output folder (empty) before the harness found the file missing.
TEST(CompareCli, MissingInputFilesAreRefusedBeforeTheOutputFolderExists) {
  expect_missing_inputs_refused("compare", "compare_missing_inputs");
}

TEST(CompareCli, BadStudyAndMissingFiles) {
  const auto dir = scratch_dir("compare_bad_study");
  std::ofstream(dir / "study.toml") << "[cases.a]\nmaterial = \"angular\"\nhalf_angle = \"30 deg\"\n"
                                       "radius = \"-3 mm\"\nreference = \"a.csv\"\n";
  auto r = run_granpen("compare study.toml", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("cone radius R"));
  EXPECT_EQ(line_count(r.output), 1u) << r.output;
  r = run_granpen("compare missing.toml", dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.output, HasSubstr("missing.toml"));
}

// `granpen run STUDY.toml`: the main job on a user study (here CSV references, no DEM): the
// closed-form curve and slip-line field of each case, the report with the references' ratios.
TEST(RunStudyCli, UserStudyGivesModelFieldAndReport) {
  const auto dir = scratch_dir("run_user_study");
  write_references(dir);
  std::ofstream(dir / "study.toml") << kStudy;
  const auto r = run_granpen("run study.toml --out-dir out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* step : {"study 'csv' (study.toml), 1 case(s)", "[1/4]", "[2/4]", "[3/4]",
                           "[4/4]", "D_TS = 2", "D_LB = 0.5"})
    EXPECT_THAT(r.output, HasSubstr(step));
  EXPECT_EQ(read_csv(dir / "out/wg_malt_curve.csv").rows(), 100u);
  EXPECT_THAT(read_text_file(dir / "out/slipline_field.vtu"), HasSubstr("<VTKFile"));
  const auto j = nlohmann::json::parse(read_text_file(dir / "out/report/study.json"));
  EXPECT_NEAR(j["cases"][0]["D_TS"]["mean"].get<double>(), 2.0, 1e-4);
  EXPECT_FALSE(std::filesystem::exists(dir / "out/inputs/default_dem.toml"));
}

TEST(RunStudyCli, SeveralCasesPrefixTheirModelFiles) {
  const auto dir = scratch_dir("run_user_study2");
  write_references(dir);
  std::string two = kStudy;
  two += "[cases.s30b]\nmaterial = \"spherical\"\nhalf_angle = \"30 deg\"\nradius = \"12 mm\"\n"
         "cohesion = [\"0 Pa\"]\nreference = [\"dry.csv\"]\n";
  std::ofstream(dir / "study.toml") << two;
  const auto r = run_granpen("run study.toml --out-dir out --model-only", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("case s30b (SPHERICAL, Theta = 30 deg, R = 12 mm, C = 0 Pa)"));
  EXPECT_THAT(r.output, HasSubstr("case s30 (SPHERICAL, Theta = 30 deg, R = 12 mm, C = 96 Pa)"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/s30_wg_malt_curve.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/s30b_wg_malt_summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out/report"));
}

// A dry study (C' = 0 only): no stress on the free surface, which slipline::validate refuses;
// step 2 used to stop the run there with that error, after step 1's files were written. Now
// the pure self-weight net (small surcharge, as `granpen field` draws it) is the field.
TEST(RunStudyCli, DryStudyGetsTheSelfWeightField) {
  const auto dir = scratch_dir("run_dry_study");
  write_references(dir);
  std::ofstream(dir / "study.toml") << "[study]\nname = \"dry\"\nslipline_n = 20\n[cases.s30]\n"
                                       "material = \"spherical\"\nhalf_angle = \"30 deg\"\n"
                                       "radius = \"12 mm\"\ncohesion = [\"0 Pa\"]\nreference = [\"dry.csv\"]\n";
  const auto r = run_granpen("run study.toml --out-dir out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("C' = 0 Pa (self-weight net, surcharge q = "));
  EXPECT_THAT(r.output, HasSubstr("D_TS = 2"));
  EXPECT_THAT(read_text_file(dir / "out/slipline_field.vtu"), HasSubstr("<VTKFile"));
}

// run used to stop at step 3 on a missing reference file, leaving the files of steps 1-2.
TEST(RunStudyCli, MissingReferenceIsRefusedBeforeAnythingIsWritten) {
  expect_missing_inputs_refused("run", "run_missing_ref");
}

TEST(RunStudyCli, BadStudyIsOneLineAndWritesNothing) {
  const auto dir = scratch_dir("run_bad_study");
  std::ofstream(dir / "study.toml") << "[cases.a]\nmaterial = \"angular\"\nhalf_angle = \"30 deg\"\n"
                                       "radius = \"-3 mm\"\nreference = \"a.csv\"\n";
  auto r = run_granpen("run study.toml --out-dir out", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("cone radius R"));
  EXPECT_EQ(line_count(r.output), 1u) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  r = run_granpen("run missing.toml", dir);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.output, HasSubstr("missing.toml"));
  EXPECT_EQ(line_count(r.output), 1u) << r.output;
  r = run_granpen("run study.toml --threads -2", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--threads = -2"));
}

}  // namespace
}  // namespace granpen::test
