// Determinism: the same case, layer and seed give byte-identical outputs (force-depth series and
// checkpoint) run after run, and for every thread count: every sum over contacts runs in an
// order fixed by the neighbour list, not by the split of the work between threads
// (dem/system.hpp). The thread test runs an 8 mm stroke through the tiny layer, long enough for
// the contacts to churn (neighbour lists rebuilt, grains pushed aside).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/csv.hpp"
#include "regression/dem_run_support.hpp"

namespace granpen::test {
namespace {

// The tiny case (dem_run_support.hpp) pushed 8 mm deep at 200 mm/s with the largest recommended
// time step (0.4 Rayleigh times): about 3 800 steps of 235 grains, 21 neighbour rebuilds.
std::string stroke_case() {
  return tiny_case_with({{"stop_depth", "\"8 mm\""}, {"speed", "\"200 mm/s\""},
                         {"gap", "\"2 mm\""},  // (0.5 mm: the cone starts inside a grain that sticks out)
                         {"relax_time", "\"0.002 s\""}, {"rayleigh_fraction", "0.4"},
                         {"checkpoint_interval", "\"0.01 s\""}});
}

struct RunOutput {
  int code = -1;
  std::string csv, checkpoint;
};

// `floor`: the stroke may end within a grain diameter of the floor (the 8 mm stroke in the
// 10 mm tiny layer does: the aim is churning contacts, not a force free of the floor).
RunOutput penetrate(const fs::path& dir, const std::string& tag, int threads, bool floor = false) {
  RunOutput r;
  auto args = penetrate_args(dir / "case.toml", dir / tag, threads);
  if (floor) args.emplace_back("--allow-floor-contact");
  r.code = run_to_end(args, dir / (tag + ".log"));
  r.csv = read_all(dir / tag / "force_depth.csv");
  r.checkpoint = read_all(dir / tag / "checkpoint.bin");
  return r;
}

TEST(Determinism, SameSeedAndThreadsGiveBitIdenticalOutputs) {
  const fs::path dir = regression_dir("determinism");
  std::ofstream(dir / "case.toml") << kTinyPenetrationCase;
  const RunOutput a1 = penetrate(dir, "a1", 1), b1 = penetrate(dir, "b1", 1);
  ASSERT_EQ(a1.code, 0) << read_all(dir / "a1.log");
  ASSERT_EQ(b1.code, 0) << read_all(dir / "b1.log");
  EXPECT_FALSE(a1.csv.empty());
  EXPECT_EQ(a1.csv, b1.csv) << "one thread: force-depth series differ between two identical runs";
  EXPECT_TRUE(a1.checkpoint == b1.checkpoint) << "one thread: final checkpoints differ";

  const RunOutput a2 = penetrate(dir, "a2", 2), b2 = penetrate(dir, "b2", 2);
  ASSERT_EQ(a2.code, 0) << read_all(dir / "a2.log");
  ASSERT_EQ(b2.code, 0) << read_all(dir / "b2.log");
  EXPECT_EQ(a2.csv, b2.csv) << "two threads: force-depth series differ between two identical runs";
  EXPECT_TRUE(a2.checkpoint == b2.checkpoint) << "two threads: final checkpoints differ";

  EXPECT_EQ(a1.csv, a2.csv) << "1 and 2 threads: force-depth series differ";
  EXPECT_TRUE(a1.checkpoint == a2.checkpoint) << "1 and 2 threads: final checkpoints differ";
  fs::remove_all(dir);
}

TEST(Determinism, OneTwoAndThreeThreadsGiveTheSameBytesOverAnEightMillimetreStroke) {
  const fs::path dir = regression_dir("threads");
  std::ofstream(dir / "case.toml") << stroke_case();
  const RunOutput t1 = penetrate(dir, "t1", 1, true), t2 = penetrate(dir, "t2", 2, true),
                  t3 = penetrate(dir, "t3", 3, true);
  ASSERT_EQ(t1.code, 0) << read_all(dir / "t1.log");
  ASSERT_EQ(t2.code, 0) << read_all(dir / "t2.log");
  ASSERT_EQ(t3.code, 0) << read_all(dir / "t3.log");
  const Table t = parse_csv(t1.csv, "t1");
  const auto& depth = t.columns[t.index("depth_m")];
  const auto& fz = t.columns[t.index("F_z_N")];
  ASSERT_FALSE(depth.empty());
  EXPECT_GE(depth.back(), 0.008 - 1e-9) << "the stroke ended short of 8 mm";
  EXPECT_GT(*std::max_element(fz.begin(), fz.end()), 0.0) << "the cone never touched a grain";
  const std::string summary = read_all(dir / "t1" / "summary.json");
  const auto at = summary.find("\"neighbour_rebuilds\": ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_GE(std::stoi(summary.substr(at + 22)), 10) << "the contacts hardly changed: " << summary;
  EXPECT_EQ(t1.csv, t2.csv) << "1 and 2 threads: force-depth series differ";
  EXPECT_EQ(t1.csv, t3.csv) << "1 and 3 threads: force-depth series differ";
  EXPECT_TRUE(t1.checkpoint == t2.checkpoint) << "1 and 2 threads: final checkpoints differ";
  EXPECT_TRUE(t1.checkpoint == t3.checkpoint) << "1 and 3 threads: final checkpoints differ";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpen::test
