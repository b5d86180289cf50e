// Progress when standard error is not a terminal (batch jobs, notebooks): plain lines, one per
// report, no carriage returns, at most one per GRANPEN_PROGRESS_INTERVAL, percent rising to
// 100 %; --quiet prints nothing.
#include <chrono>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.hpp"
#include "core/atomic_file.hpp"

namespace granpen::test {
namespace {

using ::testing::HasSubstr;

#define TINY_CASE GRANPEN_SOURCE_DIR "/cases/study/tiny_dem.toml"
#define TINY_LAYER GRANPEN_SOURCE_DIR "/tests/regression/data/tiny_layer.dump"

struct Timed {
  CliResult r;
  std::string err;
  double seconds = 0.0;
};

// `granpen ARGS` with standard error into a file (not a terminal), standard output apart.
Timed penetrate(const std::filesystem::path& dir, const std::string& env, const std::string& extra) {
  Timed t;
  const auto t0 = std::chrono::steady_clock::now();
  t.r = run_shell("cd '" + dir.string() + "' && " + env + " '" GRANPEN_EXE "' dem penetrate " TINY_CASE
                  " --layer " TINY_LAYER " -o run --threads 1 " + extra + " 2> err.txt");
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.err = read_text_file(dir / "err.txt");
  return t;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(ProgressCli, PlainLinesWhenStderrIsAFile) {
  const auto dir = scratch_dir("progress_plain");
  const Timed t = penetrate(dir, "GRANPEN_PROGRESS_INTERVAL=0.2", "");
  ASSERT_EQ(t.r.exit_code, 0) << t.r.output << t.err;
  EXPECT_EQ(t.err.find('\r'), std::string::npos) << t.err;
  EXPECT_EQ(t.err.find('\033'), std::string::npos) << t.err;
  ASSERT_FALSE(t.err.empty());
  EXPECT_EQ(t.err.back(), '\n');
  const std::regex line(R"(granpen dem penetrate: penetrate: (\d+\.\d) % \((\d+)/(\d+) steps\), \d+ steps/s, 235 particles, ETA .*)");
  double last = -1.0;
  const auto lines = lines_of(t.err);
  for (const auto& l : lines) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << l;
    const double pct = std::stod(m[1].str());
    EXPECT_GE(pct, last) << t.err;
    last = pct;
  }
  EXPECT_EQ(last, 100.0) << t.err;  // the last report is the end of the run
  // At most one line per 0.2 s, plus the first and the last.
  EXPECT_LE(static_cast<double>(lines.size()), t.seconds / 0.2 + 2.0) << t.err;
  // The summary stays on standard output.
  EXPECT_THAT(t.r.output, HasSubstr("235 particles"));
}

TEST(ProgressCli, AtMostOneLinePerInterval) {
  const auto dir = scratch_dir("progress_slow");
  const Timed t = penetrate(dir, "GRANPEN_PROGRESS_INTERVAL=1000", "");
  ASSERT_EQ(t.r.exit_code, 0) << t.r.output << t.err;
  const auto lines = lines_of(t.err);
  ASSERT_GE(lines.size(), 1u);
  EXPECT_LE(lines.size(), 2u) << t.err;  // the first report and the last (forced) one
  EXPECT_THAT(lines.back(), HasSubstr("penetrate: 100.0 %"));
}

TEST(ProgressCli, QuietPrintsNothing) {
  const auto dir = scratch_dir("progress_quiet");
  const Timed t = penetrate(dir, "GRANPEN_PROGRESS_INTERVAL=0.2", "--quiet --depth 0.5mm");
  ASSERT_EQ(t.r.exit_code, 0) << t.r.output << t.err;
  EXPECT_EQ(t.err, "");
  EXPECT_EQ(t.r.output, "");
}

TEST(ProgressCli, BadIntervalWarnsAndUsesTheDefault) {
  const auto dir = scratch_dir("progress_bad_interval");
  const Timed t = penetrate(dir, "GRANPEN_PROGRESS_INTERVAL=often", "--depth 0.5mm");
  ASSERT_EQ(t.r.exit_code, 0) << t.r.output << t.err;
  EXPECT_THAT(t.err, HasSubstr("GRANPEN_PROGRESS_INTERVAL = 'often' is not a number of seconds"));
}

// A study of the tiny DEM case, dry and wet: two penetrations on one layer.
std::filesystem::path tiny_study(const std::filesystem::path& dir) {
  write_file_atomic(dir / "tiny_study.toml",
                    "[study]\nname = \"tiny\"\nslipline_n = 20\n[cases.t30]\nmaterial = \"spherical\"\n"
                    "half_angle = \"30 deg\"\nradius = \"5 mm\"\ncohesion = [\"0 Pa\", \"9.6 Pa\"]\n"
                    "dem_case = \"" TINY_CASE "\"\n");
  return dir / "tiny_study.toml";
}

TEST(ProgressCli, CompareShowsEveryRunAndTheOverallEta) {
  const auto dir = scratch_dir("progress_compare");
  const auto study = tiny_study(dir);
  const CliResult r = run_shell("cd '" + dir.string() + "' && GRANPEN_PROGRESS_INTERVAL=0.2 '" GRANPEN_EXE
                                "' compare '" + study.string() + "' --out-dir out --threads 1 --no-plots 2> err.txt");
  const std::string err = read_text_file(dir / "err.txt");
  ASSERT_EQ(r.exit_code, 0) << r.output << err;
  const std::regex line(R"(granpen compare: (.*) \| DEM run (\d) of 2, all runs (\d+\.\d) %, ETA (.*))");
  double last = -1.0;
  std::set<std::string> runs;
  for (const auto& l : lines_of(err)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << l;
    const double pct = std::stod(m[3].str());
    EXPECT_GE(pct, last) << err;
    last = pct;
    runs.insert(m[2].str());
  }
  EXPECT_TRUE(runs.count("2")) << err;  // the second penetration reported too
  EXPECT_GT(last, 50.0) << err;
  EXPECT_THAT(err, HasSubstr("t30_C9.6 penetrate: "));
  EXPECT_THAT(r.output, HasSubstr("report: "));  // the messages stay on standard output
}

TEST(ProgressCli, QuietStudiesPrintNothing) {
  const auto dir = scratch_dir("progress_compare_quiet");
  const auto study = tiny_study(dir);
  const CliResult c = run_granpen("compare '" + study.string() + "' --out-dir out --threads 1 --no-plots --quiet", dir,
                                  "export GRANPEN_PROGRESS_INTERVAL=0.2");
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(c.output, "");
  const CliResult r = run_granpen("run --model-only --quiet --out-dir run", dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "wg_malt_curve.csv"));
}

}  // namespace
}  // namespace granpen::test
