// Determinism (issue 7): the same case, layer, seed and thread count give byte-identical
// outputs (force-depth series and checkpoint); a different thread count changes the order of
// floating-point sums, so the series agree only within a stated tolerance
// (docs/reliability.md): every row's F_z within kThreadForceTol of the largest |F_z| of the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/csv.hpp"
#include "regression/dem_run_support.hpp"

namespace granpen::test {
namespace {

// 1 vs 2 threads: F_z rows within this fraction of max |F_z| (measured 7e-8 on the tiny case, docs/reliability.md).
constexpr double kThreadForceTol = 1e-5;

struct RunOutput {
  int code = -1;
  std::string csv, checkpoint;
};

RunOutput penetrate(const fs::path& dir, const std::string& tag, int threads) {
  RunOutput r;
  r.code = run_to_end(penetrate_args(dir / "case.toml", dir / tag, threads), dir / (tag + ".log"));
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

  // 1 vs 2 threads: same rows (depths), forces within the stated tolerance.
  const Table t1 = parse_csv(a1.csv, "a1"), t2 = parse_csv(a2.csv, "a2");
  ASSERT_EQ(t1.rows(), t2.rows());
  const auto& d1 = t1.columns[t1.index("depth_m")];
  const auto& d2 = t2.columns[t2.index("depth_m")];
  const auto& f1 = t1.columns[t1.index("F_z_N")];
  const auto& f2 = t2.columns[t2.index("F_z_N")];
  double fmax = 0.0, dev = 0.0;
  for (std::size_t i = 0; i < t1.rows(); ++i) {
    EXPECT_NEAR(d1[i], d2[i], 1e-12) << "row " << i;
    fmax = std::max(fmax, std::abs(f1[i]));
    dev = std::max(dev, std::abs(f1[i] - f2[i]));
  }
  ASSERT_GT(fmax, 0.0) << "the cone never touched a grain";
  std::cout << "1 vs 2 threads: max |dF_z| = " << dev << " N of max |F_z| = " << fmax << " N ("
            << dev / fmax << ")\n";
  EXPECT_LE(dev, kThreadForceTol * fmax);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granpen::test
