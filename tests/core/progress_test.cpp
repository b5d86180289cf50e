// core/progress: the ETA over many runs on synthetic timings, the throttled plain lines, the
// interval variable.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/progress.hpp"

namespace granpen {
namespace {

TEST(EtaEstimator, NoEstimateBeforeWorkIsDone) {
  EtaEstimator e(1000.0);
  EXPECT_FALSE(e.eta_seconds());
  e.update(0.0, 5.0);  // time spent (e.g. packing) but no penetration step yet
  EXPECT_FALSE(e.eta_seconds());
  EXPECT_DOUBLE_EQ(e.fraction(), 0.0);
}

TEST(EtaEstimator, ConstantRateOverSeveralRuns) {
  // Four runs of 1000 steps at 100 steps/s: after 1.5 runs (15 s) 2.5 runs are left (25 s).
  EtaEstimator e;
  for (int i = 0; i < 4; ++i) e.add_work(1000.0);
  e.update(1500.0, 15.0);
  ASSERT_TRUE(e.eta_seconds());
  EXPECT_NEAR(*e.eta_seconds(), 25.0, 1e-9);
  EXPECT_NEAR(e.fraction(), 0.375, 1e-12);
  e.update(4000.0, 40.0);
  EXPECT_NEAR(*e.eta_seconds(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(e.fraction(), 1.0);
}

TEST(EtaEstimator, ReusedWorkCountsAsDoneButNotInTheRate) {
  // Two of four runs reused (no time): the rate comes from the third alone (500 steps in 10 s
  // = 50 steps/s), so the 1500 steps left take 30 s, not the 1500 * 10 / 2500 = 6 s the reused
  // work would suggest.
  EtaEstimator e(4000.0);
  e.skip(2000.0);
  e.update(500.0, 10.0);
  ASSERT_TRUE(e.eta_seconds());
  EXPECT_NEAR(*e.eta_seconds(), 30.0, 1e-9);
  EXPECT_NEAR(e.fraction(), 0.625, 1e-12);
}

TEST(EtaEstimator, FollowsAChangeOfRate) {
  // Slower later runs (larger cones): the estimate grows as the measured rate falls.
  EtaEstimator e(3000.0);
  e.update(1000.0, 10.0);
  const double early = *e.eta_seconds();  // 2000 steps at 100 steps/s
  e.update(1500.0, 30.0);                 // the next 500 took 20 s
  const double later = *e.eta_seconds();  // 1500 steps at 50 steps/s
  EXPECT_NEAR(early, 20.0, 1e-9);
  EXPECT_NEAR(later, 30.0, 1e-9);
}

TEST(ProgressDuration, Formats) {
  EXPECT_EQ(format_duration(12.4), "12 s");
  EXPECT_EQ(format_duration(185.0), "3 min 05 s");
  EXPECT_EQ(format_duration(7800.0), "2 h 10 min");
  EXPECT_EQ(format_duration(-1.0), "?");
}

TEST(ProgressInterval, ParsesSeconds) {
  EXPECT_EQ(parse_progress_interval("2"), 2.0);
  EXPECT_EQ(parse_progress_interval("0.5 s"), 0.5);
  EXPECT_EQ(parse_progress_interval("10s"), 10.0);
  EXPECT_FALSE(parse_progress_interval("fast"));
  EXPECT_FALSE(parse_progress_interval("-1"));
  EXPECT_FALSE(parse_progress_interval("2 min"));
}

std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
  return s;
}

TEST(ProgressLine, PlainLinesAreThrottledAndTerminated) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line(f, ProgressStyle{false, 1.0e6}, "job: ");
    line.show("1 %");   // the first report always prints
    line.show("2 %");   // within the interval: dropped
    line.show("3 %");
    line.show("100 %", true);  // forced: printed
  }
  EXPECT_EQ(contents(f), "job: 1 %\njob: 100 %\n");
  std::fclose(f);
}

TEST(ProgressLine, LiveLineIsRewrittenAndEndedOnce) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line(f, ProgressStyle{true, 5.0});
    line.show("a");
    line.show("b", true);
    line.finish();
    line.finish();  // nothing more
  }
  EXPECT_EQ(contents(f), "\ra\033[K\rb\033[K\n");
  std::fclose(f);
}

}  // namespace
}  // namespace granpen
