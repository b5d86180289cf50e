// Crash and resume (issue 7): `granpen dem penetrate` on a tiny layer is killed with SIGKILL,
// SIGINT or SIGTERM at a random moment after its first checkpoint, resumed with --resume, and
// its final force-depth series must be byte-identical to an uninterrupted run with the same
// thread count. A checkpoint from another format version, a truncated one and a corrupted one
// are refused with a one-line message and a non-zero exit, and leave the run folder as it was.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <random>

#include "regression/dem_run_support.hpp"

namespace granpen::test {
namespace {

using ::testing::HasSubstr;

constexpr int kThreads = 1;

// ctest runs every TEST in a process of its own (gtest_discover_tests): the reference run is
// made once per process, so the signals share one TEST and the refusals another.
class CrashResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(regression_dir("crash_resume"));
    std::ofstream(*dir_ / "case.toml") << kTinyPenetrationCase;
    const auto t0 = std::chrono::steady_clock::now();
    ref_code_ = run_to_end(penetrate_args(*dir_ / "case.toml", *dir_ / "ref", kThreads), *dir_ / "ref.log");
    ref_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    reference_ = new std::string(read_all(*dir_ / "ref" / "force_depth.csv"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete reference_;
  }

  // Starts a run, waits for its first checkpoint, then sends `sig` after a random delay of up
  // to 40 % of the reference run's wall time; returns the wait status of the killed run.
  static int run_and_kill(const fs::path& out, int sig, const std::string& tag) {
    const Child c = spawn_granpen(penetrate_args(*dir_ / "case.toml", out, kThreads), *dir_ / (tag + ".log"));
    EXPECT_GT(c.pid, 0);
    int status = 0;
    while (!fs::exists(out / "checkpoint.bin")) {
      if (child_ended(c, status)) {
        ADD_FAILURE() << tag << ": run ended before its first checkpoint\n" << read_all(c.log);
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::random_device rd;
    std::uniform_real_distribution<double> u(0.0, 0.4 * ref_seconds_);
    const double delay = u(rd);
    std::cout << tag << ": signal " << sig << " " << delay << " s after the first checkpoint\n";
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    if (child_ended(c, status)) {
      ADD_FAILURE() << tag << ": run finished before the signal (delay " << delay << " s)";
      return status;
    }
    ::kill(c.pid, sig);
    return wait_child(c);
  }

  static void check_resume_matches(const fs::path& out, const std::string& tag) {
    const int code = run_to_end(penetrate_args(*dir_ / "case.toml", out, kThreads, out), *dir_ / (tag + "_resume.log"));
    ASSERT_EQ(code, 0) << read_all(*dir_ / (tag + "_resume.log"));
    EXPECT_EQ(read_all(out / "force_depth.csv"), *reference_)
        << tag << ": the resumed force-depth series differs from the uninterrupted run";
    EXPECT_THAT(read_all(out / "summary.json"), HasSubstr("\"resumed\": true"));
  }

  static fs::path* dir_;
  static std::string* reference_;
  static int ref_code_;
  static double ref_seconds_;
};

fs::path* CrashResume::dir_ = nullptr;
std::string* CrashResume::reference_ = nullptr;
int CrashResume::ref_code_ = -1;
double CrashResume::ref_seconds_ = 0.0;

TEST_F(CrashResume, SigkillSigintSigtermThenResumeGiveTheSameForceDepthSeries) {
  ASSERT_EQ(ref_code_, 0) << read_all(*dir_ / "ref.log");
  // Rows every 0.1 mm from the first contact down to 1.5 mm.
  EXPECT_GT(std::count(reference_->begin(), reference_->end(), '\n'), 10) << *reference_;
  {
    SCOPED_TRACE("SIGKILL");
    const fs::path out = *dir_ / "kill";
    const int status = run_and_kill(out, SIGKILL, "sigkill");
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
    // Whatever was on disk at the kill is a complete file (written by temp + rename).
    ASSERT_TRUE(fs::exists(out / "checkpoint.bin"));
    check_resume_matches(out, "sigkill");
  }
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string tag = sig == SIGINT ? "sigint" : "sigterm";
    SCOPED_TRACE(tag);
    const fs::path out = *dir_ / tag;
    const int status = run_and_kill(out, sig, tag);
    ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
    // The run stops at the next step, writes a checkpoint and says how to continue; the exit
    // code is 128 + the signal.
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << read_all(*dir_ / (tag + ".log"));
    EXPECT_THAT(read_all(*dir_ / (tag + ".log")), HasSubstr("continue with --resume"));
    check_resume_matches(out, tag);
  }
}

// A checkpoint that is not the one this granpen wrote for this case must be refused before
// anything is written: one line naming the file and what is wrong, non-zero exit.
class BadCheckpoint : public CrashResume {
 protected:
  static std::string refused(const std::string& tag, const std::string& bytes) {
    const fs::path run = *dir_ / tag;
    fs::create_directories(run);
    std::ofstream(run / "checkpoint.bin", std::ios::binary) << bytes;
    const auto before = fs::last_write_time(run / "checkpoint.bin");
    const fs::path log = *dir_ / (tag + ".log");
    const int code = run_to_end(penetrate_args(*dir_ / "case.toml", run, kThreads, run), log);
    const std::string out = read_all(log);
    EXPECT_NE(code, 0) << out;
    EXPECT_GT(code, 0) << "crashed: " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
    EXPECT_THAT(out, HasSubstr("checkpoint.bin")) << out;
    EXPECT_FALSE(fs::exists(run / "force_depth.csv")) << "a refused resume wrote a force series";
    EXPECT_FALSE(fs::exists(run / "summary.json"));
    EXPECT_EQ(fs::last_write_time(run / "checkpoint.bin"), before);
    EXPECT_EQ(read_all(run / "checkpoint.bin"), bytes) << "the refused checkpoint was changed";
    return out;
  }
};

std::string good_checkpoint(const fs::path& dir) { return read_all(dir / "ref" / "checkpoint.bin"); }

TEST_F(BadCheckpoint, OlderTruncatedAndCorruptedCheckpointsAreRefused) {
  ASSERT_EQ(ref_code_, 0) << read_all(*dir_ / "ref.log");
  // Another format version: both versions named.
  {
  std::string ck = good_checkpoint(*dir_);
  const std::size_t at = std::strlen("GRANPEN-DEM-CHECKPOINT") + 1;
  ASSERT_GT(ck.size(), at + 4);
  std::uint32_t version = 0;
  std::memcpy(&version, ck.data() + at, sizeof version);
  ASSERT_GT(version, 0u);
  const std::uint32_t older = version - 1;
  std::memcpy(ck.data() + at, &older, sizeof older);
  const std::string out = refused("old_version", ck);
  EXPECT_THAT(out, HasSubstr("checkpoint version " + std::to_string(older)));
  EXPECT_THAT(out, HasSubstr("reads version " + std::to_string(version)));
  }
  const std::string ck = good_checkpoint(*dir_);
  for (const std::size_t keep : {std::size_t{0}, std::size_t{10}, std::size_t{30}, ck.size() / 2, ck.size() - 1}) {
    SCOPED_TRACE("kept " + std::to_string(keep) + " of " + std::to_string(ck.size()) + " bytes");
    const std::string out = refused("truncated_" + std::to_string(keep), ck.substr(0, keep));
    EXPECT_THAT(out, ::testing::AnyOf(HasSubstr("truncated"), HasSubstr("not a granpen DEM checkpoint")));
  }
  // One flipped bit in the header, in the force rows, in the particle state and in the last byte.
  for (const std::size_t at : {std::size_t{40}, ck.size() / 10, ck.size() / 2, ck.size() - 1}) {
    SCOPED_TRACE("bit flipped at byte " + std::to_string(at) + " of " + std::to_string(ck.size()));
    std::string bad = ck;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    const std::string out = refused("corrupt_" + std::to_string(at), bad);
    EXPECT_THAT(out, ::testing::AnyOf(HasSubstr("corrupt"), HasSubstr("another case"),
                                      HasSubstr("truncated")));
  }
  // Appended garbage.
  const std::string out = refused("corrupt_tail", ck + "garbage");
  EXPECT_THAT(out, ::testing::AnyOf(HasSubstr("corrupt"), HasSubstr("trailing")));
}

}  // namespace
}  // namespace granpen::test
