// The command line of two reliability promises of the DEM engine:
//  - `dem penetrate --resume` with changed physics (here `[contact] restitution = 0.3` added to
//    the case) is refused: exit 2, one line naming the parameter with its old and new value,
//    the run folder untouched; `--allow-change stop_depth` with a deeper `--depth` continues the
//    run and summary.json records the change;
//  - `--threads` above what the machine and OpenMP accept (100 000 crashed inside libgomp) is
//    refused by every subcommand that takes it: exit 2, one line naming --threads, the value
//    and the allowed range.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cli/cli_run.hpp"
#include "regression/dem_run_support.hpp"

namespace granpen::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string penetrate(const fs::path& case_file, const fs::path& out, const std::string& more = "",
                      int threads = 1) {
  return "dem penetrate '" + case_file.string() + "' --layer '" + tiny_layer().string() + "' -o '" +
         out.string() + "' --quiet --threads " + std::to_string(threads) + " " + more;
}

TEST(DemResumeCli, ChangedRestitutionIsRefusedAndAnExtendedStopDepthIsRecorded) {
  const fs::path dir = scratch_dir("dem_resume");
  std::ofstream(dir / "case.toml") << short_stroke_case();
  const CliResult first = run_granpen(penetrate(dir / "case.toml", dir / "run"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string csv = read_all(dir / "run" / "force_depth.csv");
  const std::string summary = read_all(dir / "run" / "summary.json");

  std::ofstream(dir / "changed.toml") << short_stroke_case() << "[contact]\nrestitution = 0.3\n";
  const CliResult r = run_granpen(penetrate(dir / "changed.toml", dir / "run", "--resume '" + (dir / "run").string() + "'"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(line_count(r.output), 1u) << r.output;
  EXPECT_THAT(r.output, HasSubstr("granpen dem: error: "));
  EXPECT_THAT(r.output, HasSubstr("checkpoint.bin: checkpoint belongs to another case or run: contact.restitution was "));
  EXPECT_THAT(r.output, HasSubstr("is now 0.3"));
  EXPECT_EQ(read_all(dir / "run" / "force_depth.csv"), csv);
  EXPECT_EQ(read_all(dir / "run" / "summary.json"), summary);

  // a deeper --depth: refused without the flag, accepted (and recorded) with it
  const std::string resume = "--resume '" + (dir / "run").string() + "' --depth 1.5mm";
  const CliResult refused = run_granpen(penetrate(dir / "case.toml", dir / "run", resume));
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("cone.stop_depth was 0.001 m, is now 0.0015 m"));
  EXPECT_EQ(read_all(dir / "run" / "summary.json"), summary);
  const CliResult extended = run_granpen(penetrate(dir / "case.toml", dir / "run", resume + " --allow-change stop_depth"));
  ASSERT_EQ(extended.exit_code, 0) << extended.output;
  const std::string after = read_all(dir / "run" / "summary.json");
  EXPECT_THAT(after, HasSubstr("\"changed_on_resume\": [\n    {\n      \"from\": \"0.001 m\",\n"
                               "      \"parameter\": \"cone.stop_depth\",\n      \"to\": \"0.0015 m\"\n    }\n  ]"));
  EXPECT_THAT(after, HasSubstr("\"stop_depth_m\": 0.0015"));
  EXPECT_GT(read_all(dir / "run" / "force_depth.csv").size(), csv.size());
  fs::remove_all(dir);
}

TEST(ThreadsCli, ACountAboveTheCapIsAnInputErrorInEverySubcommand) {
  const fs::path dir = scratch_dir("threads_cap");
  std::ofstream(dir / "case.toml") << short_stroke_case();
  std::ofstream(dir / "ref.csv") << "depth_m,F_N\n0.001,0.01\n0.002,0.04\n0.003,0.09\n";
  std::ofstream(dir / "study.toml") << "[study]\nname = \"cap\"\n[cases.s30]\nmaterial = \"spherical\"\n"
                                       "half_angle = \"30 deg\"\nradius = \"12 mm\"\ncohesion = [\"0 Pa\"]\n"
                                       "reference = [\"ref.csv\"]\n";
  const std::string c = " '" + (dir / "case.toml").string() + "'";
  const std::string layer = " --layer '" + tiny_layer().string() + "'";
  const std::string tail = " -o out --quiet --threads 100000";
  for (const std::string& args :
       {std::string("dem pack") + c + tail, std::string("dem penetrate") + c + layer + tail,
        std::string("dem repose") + c + tail,
        std::string("compare study.toml --out-dir out --threads 100000"),
        std::string("run --threads 100000 --out-dir out")}) {
    SCOPED_TRACE(args);
    const CliResult r = run_granpen(args, dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(line_count(r.output), 1u) << r.output;
    EXPECT_THAT(r.output, HasSubstr(": error: --threads = 100000 must be in 0 .. "));
    EXPECT_FALSE(fs::exists(dir / "out" / "summary.json"));
  }
  // The upper end of the range the message names is accepted (and runs).
  const CliResult r = run_granpen(std::string("dem pack") + c + tail, dir);
  const std::string tag = "must be in 0 .. ";
  const auto at = r.output.find(tag);
  ASSERT_NE(at, std::string::npos) << r.output;
  const int cap = std::stoi(r.output.substr(at + tag.size()));
  EXPECT_GE(cap, 1);
  const CliResult over = run_granpen(penetrate(dir / "case.toml", dir / "over", "", cap + 1));
  EXPECT_EQ(over.exit_code, 2) << over.output;
  const CliResult top = run_granpen(penetrate(dir / "case.toml", dir / "top", "", cap));
  EXPECT_EQ(top.exit_code, 0) << top.output;
  EXPECT_TRUE(fs::exists(dir / "top" / "force_depth.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpen::test
