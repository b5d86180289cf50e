// Checkpoints of `dem pack` and `dem repose` (issue 4, "Long runs"): a run interrupted on
// request (the SIGINT/SIGTERM path of the app) and resumed with --resume gives byte-identical
// outputs to the uninterrupted run, also when the interruptions fall in different phases; a
// checkpoint of another command, case or format version, or a corrupted one, is refused with
// a message naming the file.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/case.hpp"
#include "dem/workflow.hpp"

namespace granpen::dem {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("granpen_ckwf_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// About 90 grains of the small case in a 16 x 16 mm box, layer 8 mm: the three packing phases
// take ~2e4 steps (about a second).
DemCase tiny_pack_case() {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/small.toml");
  c.box.width_x = c.box.width_y = 0.016;
  c.box.layer_height = 0.008;
  c.box.height = 0.022;
  c.run.checkpoint_interval = 0.004;
  return c;
}

// The repose test pile, fewer grains (120).
DemCase tiny_pile_case() {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/repose_small.toml");
  c.repose.particles = 120;
  c.run.checkpoint_interval = 0.004;
  return c;
}

RunControl control(const fs::path& dir) {
  RunControl ctl;
  ctl.threads = 1;
  ctl.out_dir = dir;
  return ctl;
}

// Stops at the `n`-th poll (one poll per step).
std::function<bool()> stop_at(int n) {
  auto calls = std::make_shared<int>(0);
  return [calls, n] { return ++*calls == n; };
}

TEST(PackCheckpoint, ResumedTwiceEqualsUninterruptedRun) {
  const DemCase c = tiny_pack_case();
  const auto base = temp_dir("pack");
  fs::create_directories(base / "full");
  fs::create_directories(base / "part");
  const PackResult full = pack(c, control(base / "full"));
  ASSERT_FALSE(full.interrupted);
  ASSERT_GT(full.steps, 3000);
  // first stop early in the settling, second one in a later phase (the relax after the switch
  // or after the trim: ~60 % of the steps)
  RunControl ctl = control(base / "part");
  ctl.stop_requested = stop_at(static_cast<int>(full.steps / 5));
  const PackResult a = pack(c, ctl);
  ASSERT_TRUE(a.interrupted);
  EXPECT_FALSE(fs::exists(base / "part" / "layer.dump"));
  ASSERT_TRUE(fs::exists(base / "part" / "checkpoint.bin"));
  ResumeOptions opt;
  opt.resume_dir = base / "part";
  ctl.stop_requested = stop_at(static_cast<int>(full.steps * 3 / 5 - a.steps));
  const PackResult b = pack(c, ctl, opt);
  ASSERT_TRUE(b.interrupted);
  EXPECT_TRUE(b.resumed);
  EXPECT_GT(b.steps, a.steps);
  ctl.stop_requested = {};
  const PackResult rest = pack(c, ctl, opt);
  ASSERT_FALSE(rest.interrupted);
  EXPECT_EQ(rest.steps, full.steps);
  EXPECT_EQ(rest.kept, full.kept);
  EXPECT_EQ(rest.summary["resumed"], true);
  EXPECT_TRUE(read_text_file(base / "full" / "layer.dump") == read_text_file(base / "part" / "layer.dump"))
      << "layer.dump differs after resume";
  EXPECT_TRUE(read_text_file(base / "full" / "layer.vtp") == read_text_file(base / "part" / "layer.vtp"))
      << "layer.vtp differs after resume";
  fs::remove_all(base);
}

TEST(ReposeCheckpoint, ResumedEqualsUninterruptedRun) {
  const DemCase c = tiny_pile_case();
  const auto base = temp_dir("pile");
  fs::create_directories(base / "full");
  fs::create_directories(base / "part");
  const ReposeResult full = repose(c, control(base / "full"));
  ASSERT_FALSE(full.interrupted);
  ASSERT_GT(full.steps, 2000);
  RunControl ctl = control(base / "part");
  // in the middle of the pour (batches still to come)
  ctl.stop_requested = stop_at(static_cast<int>(full.steps / 3));
  const ReposeResult a = repose(c, ctl);
  ASSERT_TRUE(a.interrupted);
  EXPECT_LT(a.poured, full.poured);
  EXPECT_FALSE(fs::exists(base / "part" / "summary.json"));
  ctl.stop_requested = {};
  ResumeOptions opt;
  opt.resume_dir = base / "part";
  const ReposeResult rest = repose(c, ctl, opt);
  ASSERT_FALSE(rest.interrupted);
  EXPECT_TRUE(rest.resumed);
  EXPECT_EQ(rest.steps, full.steps);
  EXPECT_EQ(rest.on_disk, full.on_disk);
  EXPECT_EQ(rest.angle_height, full.angle_height);
  EXPECT_TRUE(read_text_file(base / "full" / "profile.csv") == read_text_file(base / "part" / "profile.csv"));
  EXPECT_TRUE(read_text_file(base / "full" / "pile.vtp") == read_text_file(base / "part" / "pile.vtp"))
      << "pile.vtp differs after resume";
  fs::remove_all(base);
}

// One interrupted pack leaves a checkpoint; every way it can be the wrong one is refused.
class CheckpointRefusal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("refuse"));
    RunControl ctl = control(*dir_);
    ctl.stop_requested = stop_at(800);
    ASSERT_TRUE(pack(tiny_pack_case(), ctl).interrupted);
    good_ = new std::string(read_text_file(*dir_ / "checkpoint.bin"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete good_;
  }
  // Writes `bytes` as a checkpoint and returns the message of the refusal of `pack --resume`.
  template <class E>
  static std::string refusal(const std::string& bytes, const DemCase& c) {
    write_file_atomic(*dir_ / "bad" / "checkpoint.bin", bytes);
    ResumeOptions opt;
    opt.resume_dir = *dir_ / "bad";
    try {
      pack(c, control(*dir_ / "bad"), opt);
    } catch (const E& e) {
      return e.what();
    }
    ADD_FAILURE() << "checkpoint accepted";
    return {};
  }
  static inline fs::path* dir_ = nullptr;
  static inline std::string* good_ = nullptr;
};

TEST_F(CheckpointRefusal, GoodOneIsAccepted) {
  fs::create_directories(*dir_ / "ok");
  write_file_atomic(*dir_ / "ok" / "checkpoint.bin", *good_);
  ResumeOptions opt;
  opt.resume_dir = *dir_ / "ok";
  RunControl ctl = control(*dir_ / "ok");
  ctl.stop_requested = stop_at(1);
  const PackResult r = pack(tiny_pack_case(), ctl, opt);
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.resumed);
}

TEST_F(CheckpointRefusal, CorruptedTruncatedOldVersionOtherCaseOtherCommand) {
  fs::create_directories(*dir_ / "bad");
  const DemCase c = tiny_pack_case();
  std::string flipped = *good_;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  EXPECT_THAT(refusal<FileError>(flipped, c), HasSubstr("checksum mismatch"));
  EXPECT_THAT(refusal<FileError>(good_->substr(0, good_->size() - 100), c), HasSubstr("truncated"));
  std::string old = *good_;
  old[sizeof("GRANPEN-DEM-CHECKPOINT")] = 1;  // version 1 (the first byte of the u32 after the magic)
  const std::string msg = refusal<FileError>(old, c);
  EXPECT_THAT(msg, HasSubstr("checkpoint version 1, this granpen reads version"));
  EXPECT_THAT(msg, HasSubstr("checkpoint.bin"));
  EXPECT_THAT(refusal<FileError>("something else", c), HasSubstr("not a granpen DEM checkpoint"));
  DemCase other = c;
  other.pack.seed = c.pack.seed + 1;
  EXPECT_THAT(refusal<InputError>(*good_, other), HasSubstr("belongs to another case or run"));
  // the pack checkpoint handed to repose --resume
  write_file_atomic(*dir_ / "bad" / "checkpoint.bin", *good_);
  ResumeOptions opt;
  opt.resume_dir = *dir_ / "bad";
  try {
    repose(tiny_pile_case(), control(*dir_ / "bad"), opt);
    ADD_FAILURE() << "a pack checkpoint was accepted by repose";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("this is dem repose"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("another command (dem pack)"));
  }
}

}  // namespace
}  // namespace granpen::dem
