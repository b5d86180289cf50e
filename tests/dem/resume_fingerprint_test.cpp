// Checkpoints that know their physics: `dem penetrate --resume` with any input that shapes the
// trajectory changed (contact law, material, gravity, time step, stop depth, force interval,
// cone, layer content) is refused with an InputError naming the first difference and both
// values; --allow-change stop_depth continues a run to a new stop depth exactly as a longer run
// would go, and summary.json records it; the thread count is not part of the fingerprint,
// because results do not depend on it. Also pack and repose name their first difference.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <unistd.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/case.hpp"
#include "dem/layer.hpp"
#include "dem/workflow.hpp"
#include "regression/dem_run_support.hpp"

namespace granpen::dem {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("granpen_fp_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The tiny layer of the regression tests (235 grains) with a short stroke
// (regression/dem_run_support.hpp).
DemCase tiny_case() {
  const fs::path dir = temp_dir("case");
  write_file_atomic(dir / "case.toml", test::short_stroke_case());
  DemCase c = load_case(dir / "case.toml");
  fs::remove_all(dir);
  return c;
}

const Layer& tiny_layer() {
  static const Layer layer = read_dump(test::tiny_layer());
  return layer;
}

RunControl control(const fs::path& dir, int threads = 1) {
  RunControl ctl;
  ctl.threads = threads;
  ctl.out_dir = dir;
  return ctl;
}

std::function<bool()> stop_at(int n) {
  auto calls = std::make_shared<int>(0);
  return [calls, n] { return ++*calls == n; };
}

// One run interrupted after 1 300 steps (the relaxation and the gap take about 1 150): its
// folder is resumed with a changed input by every test.
class PenetrateResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(temp_dir("penetrate"));
    RunControl ctl = control(*dir_ / "part");
    fs::create_directories(*dir_ / "part");
    ctl.stop_requested = stop_at(1300);
    ASSERT_TRUE(penetrate(tiny_case(), tiny_layer(), ctl).interrupted);
    checkpoint_ = new std::string(read_text_file(*dir_ / "part" / "checkpoint.bin"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete checkpoint_;
  }
  // A fresh copy of the interrupted run's folder.
  static fs::path copy(const std::string& tag) {
    const fs::path d = *dir_ / tag;
    fs::remove_all(d);
    fs::create_directories(d);
    write_file_atomic(d / "checkpoint.bin", *checkpoint_);
    return d;
  }
  // The message of the refused resume of `c` (on `layer`), which must leave the folder as it was.
  static std::string refusal(const std::string& tag, const DemCase& c, const Layer& layer = tiny_layer(),
                             const PenetrateOptions& more = {}) {
    const fs::path d = copy(tag);
    PenetrateOptions opt = more;
    opt.resume_dir = d;
    try {
      penetrate(c, layer, control(d), opt);
      ADD_FAILURE() << tag << ": the changed run was resumed";
    } catch (const InputError& e) {
      EXPECT_FALSE(fs::exists(d / "force_depth.csv")) << tag;
      EXPECT_FALSE(fs::exists(d / "summary.json")) << tag;
      EXPECT_TRUE(read_text_file(d / "checkpoint.bin") == *checkpoint_) << tag;
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_THAT(msg, HasSubstr("checkpoint.bin")) << msg;
      return msg;
    }
    return {};
  }
  static inline fs::path* dir_ = nullptr;
  static inline std::string* checkpoint_ = nullptr;
};

TEST_F(PenetrateResume, ContactLawChangesAreRefusedNamingTheParameterAndBothValues) {
  DemCase c = tiny_case();
  c.contact.restitution = 0.3;
  const std::string msg = refusal("restitution", c);
  EXPECT_THAT(msg, HasSubstr("checkpoint belongs to another case or run: contact.restitution was "));
  EXPECT_THAT(msg, HasSubstr(", is now 0.3;"));
  c = tiny_case();
  c.contact.friction_pp += 0.1;
  EXPECT_THAT(refusal("friction_pp", c), HasSubstr("contact.friction_pp was"));
  c = tiny_case();
  c.contact.friction_floor = 0.9;
  EXPECT_THAT(refusal("friction_floor", c), HasSubstr("contact.friction_floor was"));
  c = tiny_case();
  c.contact.rolling = RollingModel::kCdt;
  EXPECT_THAT(refusal("rolling", c), HasSubstr("contact.rolling_model was jiang, is now cdt"));
  c = tiny_case();
  c.contact.cohesion = 5.0;
  EXPECT_THAT(refusal("cohesion", c), HasSubstr("contact.cohesion was 0 Pa, is now 5 Pa"));
  c = tiny_case();
  c.material.name = "angular";
  EXPECT_THAT(refusal("material", c), HasSubstr("material was " + tiny_case().material.name + ", is now angular"));
}

TEST_F(PenetrateResume, GravityAndTimeStepChangesAreRefused) {
  DemCase c = tiny_case();
  c.run.gravity = 1.62;
  EXPECT_THAT(refusal("gravity", c), HasSubstr("run.gravity was 9.8 m/s2, is now 1.62 m/s2"));
  c = tiny_case();
  c.run.timestep *= 0.5;
  EXPECT_THAT(refusal("timestep", c), HasSubstr("run.timestep was"));
  c = tiny_case();
  c.cone.speed = 0.1;
  EXPECT_THAT(refusal("speed", c), HasSubstr("cone.speed was 0.2 m/s, is now 0.1 m/s"));
  c = tiny_case();
  c.cone.half_angle *= 0.5;
  EXPECT_THAT(refusal("half_angle", c), HasSubstr("cone.half_angle was"));
}

TEST_F(PenetrateResume, StopConditionChangesAreRefusedWithoutAllowChange) {
  DemCase c = tiny_case();
  c.cone.stop_depth = 0.002;
  const std::string msg = refusal("stop_depth", c);
  EXPECT_THAT(msg, HasSubstr("cone.stop_depth was 0.001 m, is now 0.002 m"));
  EXPECT_THAT(msg, HasSubstr("--allow-change stop_depth"));
  PenetrateOptions deeper;
  deeper.stop_depth = 0.003;  // --depth
  EXPECT_THAT(refusal("depth_flag", tiny_case(), tiny_layer(), deeper), HasSubstr("is now 0.003 m"));
  c = tiny_case();
  c.run.force_interval = 0.0002;
  EXPECT_THAT(refusal("force_interval", c), HasSubstr("run.force_interval was 1e-04 m, is now 2e-04 m"));
}

TEST_F(PenetrateResume, ALayerWithOneGrainMovedIsRefused) {
  Layer moved = tiny_layer();
  moved.z[100] += 1e-9;
  EXPECT_THAT(refusal("layer", tiny_case(), moved), HasSubstr("layer.content was fnv1a64 "));
  Layer fewer = tiny_layer();
  for (auto* v : {&fewer.radius, &fewer.x, &fewer.y, &fewer.z}) v->pop_back();
  fewer.id.pop_back();
  EXPECT_THAT(refusal("layer_count", tiny_case(), fewer), HasSubstr("layer.particles was 235, is now 234"));
}

// The thread count is not part of the fingerprint: results do not depend on it. The run is
// resumed with 3 threads and again (after a second interruption) with 2, and ends with the
// bytes of the uninterrupted one-thread run.
TEST_F(PenetrateResume, OtherThreadCountsResumeToTheSameBytes) {
  const fs::path full = *dir_ / "full";
  fs::create_directories(full);
  ASSERT_FALSE(penetrate(tiny_case(), tiny_layer(), control(full)).interrupted);
  const fs::path d = copy("threads");
  PenetrateOptions opt;
  opt.resume_dir = d;
  RunControl ctl = control(d, 3);
  ctl.stop_requested = stop_at(100);
  ASSERT_TRUE(penetrate(tiny_case(), tiny_layer(), ctl, opt).interrupted);
  const PenetrateResult r = penetrate(tiny_case(), tiny_layer(), control(d, 2), opt);
  ASSERT_FALSE(r.interrupted);
  EXPECT_EQ(read_text_file(d / "force_depth.csv"), read_text_file(full / "force_depth.csv"));
  EXPECT_TRUE(read_text_file(d / "checkpoint.bin") == read_text_file(full / "checkpoint.bin"));
}

// --allow-change stop_depth: the finished 1 mm run, extended to 2 mm, gives the bytes of a
// 2 mm run (the partial last row of the 1 mm run is not part of its checkpoint), and
// summary.json says so; a depth the run has passed is refused.
TEST_F(PenetrateResume, AllowChangeStopDepthExtendsAFinishedRunAsALongerRun) {
  DemCase deep = tiny_case();
  deep.cone.stop_depth = 0.00205;  // between two rows: a partial last row
  const fs::path longer = *dir_ / "longer";
  fs::create_directories(longer);
  ASSERT_FALSE(penetrate(deep, tiny_layer(), control(longer)).interrupted);

  DemCase shallow = tiny_case();
  shallow.cone.stop_depth = 0.00105;
  const fs::path d = *dir_ / "extended";
  fs::create_directories(d);
  ASSERT_FALSE(penetrate(shallow, tiny_layer(), control(d)).interrupted);
  const std::string short_csv = read_text_file(d / "force_depth.csv");
  PenetrateOptions opt;
  opt.resume_dir = d;
  opt.allow_change = {"stop_depth"};
  const PenetrateResult r = penetrate(deep, tiny_layer(), control(d, 2), opt);
  ASSERT_FALSE(r.interrupted);
  const std::string long_csv = read_text_file(longer / "force_depth.csv");
  EXPECT_EQ(read_text_file(d / "force_depth.csv"), long_csv);
  EXPECT_GT(long_csv.size(), short_csv.size() + 100);
  const auto& log = r.summary["changed_on_resume"];
  ASSERT_EQ(log.size(), 1u) << r.summary.dump();
  EXPECT_EQ(log[0]["parameter"], "cone.stop_depth");
  EXPECT_EQ(log[0]["from"], "0.00105 m");
  EXPECT_EQ(log[0]["to"], "0.00205 m");
  EXPECT_EQ(r.summary["stop_depth_m"], 0.00205);
  // resumed again without a change: the log is kept
  PenetrateOptions plain;
  plain.resume_dir = d;
  const PenetrateResult again = penetrate(deep, tiny_layer(), control(d), plain);
  EXPECT_EQ(again.summary["changed_on_resume"], log);
  EXPECT_EQ(read_text_file(d / "force_depth.csv"), long_csv);
  // back to 1 mm: passed
  try {
    penetrate(shallow, tiny_layer(), control(d), opt);
    ADD_FAILURE() << "a stop depth the run has passed was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("the run has passed the new stop depth 1.05 mm"));
  }
}

TEST_F(PenetrateResume, AllowChangeTakesOnlyStopDepthAndNeedsResume) {
  PenetrateOptions opt;
  opt.allow_change = {"stop_depth"};
  EXPECT_THROW(penetrate(tiny_case(), tiny_layer(), control(*dir_), opt), InputError);
  opt.resume_dir = copy("allow_gravity");
  opt.allow_change = {"gravity"};
  try {
    penetrate(tiny_case(), tiny_layer(), control(*opt.resume_dir), opt);
    ADD_FAILURE() << "--allow-change gravity was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("--allow-change gravity: only stop_depth"));
  }
}

}  // namespace
}  // namespace granpen::dem
