// Every file under cases/ runs as its README or header comment says, shortened where a full run
// takes minutes (fewer and coarser FE increments, a small DEM stop depth), and gives sensible
// output. Files that cannot run here (hours of DEM, or the shared benchmark layer) are listed
// in kNotRun with the reason and what is checked instead; a new file in cases/ that is in
// neither list fails the test. Label `cases` (about half a minute in all).
#include <filesystem>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "dem/case.hpp"
#include "dem/cone.hpp"
#include "dem/cone_start.hpp"
#include "dem/layer.hpp"

namespace granpen::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kCases = fs::path(GRANPEN_SOURCE_DIR) / "cases";
const std::string kExe = GRANPEN_EXE;

// Files of cases/ the tests below run (relative to cases/).
const std::set<std::string> kRun = {
    "materials/angular.toml", "materials/spherical.toml",
    "field/shield_circle_tresca.toml", "field/prandtl_strip.toml", "field/rough_strip_weight.toml",
    "field/cone_angular_60.toml",
    "fem/prandtl_strip.toml", "fem/shield_circle.toml", "fem/circle_phi30_surcharge.toml",
    "fem/angular_cone30.toml", "fem/angular_cone75_rough.toml",
    "dem/small.toml", "study/tiny_dem.toml", "dem/repose_small.toml",
    "dem/liggghts_bench.toml", "dem/liggghts_bench_cdt.toml", "dem/liggghts_bench_jiang.toml",
    "dem/liggghts_bench_jiang_wet.toml", "study/liggghts_bench.toml",
};

// `granpen ARGS` in `dir`.
CliResult granpen_in(const fs::path& dir, const std::string& args) {
  return run_shell("cd '" + dir.string() + "' && '" + kExe + "' " + args + " 2>&1");
}

// The path of a file of cases/ that is run (listed in kRun).
std::string path_of(const std::string& rel) {
  EXPECT_TRUE(kRun.count(rel)) << rel << " is run but not listed in kRun";
  return (kCases / rel).string();
}

nlohmann::json json_of(const fs::path& p) { return nlohmann::json::parse(read_text_file(p)); }

// --- materials: `granpen model --material FILE` (cases/materials are the built-in ones) -----
TEST(ShippedCases, Materials) {
  const auto dir = scratch_dir("cases_materials");
  for (const char* m : {"materials/angular.toml", "materials/spherical.toml"}) {
    SCOPED_TRACE(m);
    const auto r = granpen_in(dir, "model --material " + path_of(m) +
                                       " --half-angle 30deg --radius 28.6mm --cohesion 100Pa --json m.json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = json_of(dir / "m.json");
    // K_phi of the materials' phi (21 and about 37 deg, Table 1) lies between 5 and 100
    EXPECT_GT(j["K_phi"].get<double>(), 5.0) << j.dump();
    EXPECT_LT(j["K_phi"].get<double>(), 100.0) << j.dump();
  }
}

// --- field: `granpen field FILE` from a scratch folder (cases/field/README.md) -------------
TEST(ShippedCases, SlipLineFields) {
  const auto dir = scratch_dir("cases_field");
  struct Expect {
    const char* file;
    const char* key;
    double value, tolerance;  // relative
  };
  // the "expect" column of cases/field/README.md
  for (const Expect& e : {Expect{"field/shield_circle_tresca.toml", "N_c", 5.69, 0.01},
                          Expect{"field/prandtl_strip.toml", "N_q", 18.4011, 1e-4},
                          Expect{"field/rough_strip_weight.toml", "average_pressure_Pa", 30344.0, 1e-3},
                          Expect{"field/cone_angular_60.toml", "N_q", 0.943 * 41.937, 0.01}}) {
    SCOPED_TRACE(e.file);
    const auto r = granpen_in(dir, "field " + path_of(e.file) + " --json r.json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NEAR(json_of(dir / "r.json")[e.key].get<double>(), e.value, e.tolerance * e.value) << r.output;
  }
}

// --- fem: `granpen fem FILE`, 2 increments on a coarse mesh (cases/fem/README.md) ----------
TEST(ShippedCases, FiniteElementCases) {
  const auto dir = scratch_dir("cases_fem");
  struct Expect {
    const char* file;
    const char* key;
    double value;  // README "expect"; the short run lies within 15 %
  };
  for (const Expect& e : {Expect{"fem/prandtl_strip.toml", "N_c_equivalent", 5.142},
                          Expect{"fem/shield_circle.toml", "N_c_equivalent", 5.69},
                          Expect{"fem/circle_phi30_surcharge.toml", "limit_pressure_Pa", 29.45e3},
                          Expect{"fem/angular_cone30.toml", "K_phi", 27.73},
                          Expect{"fem/angular_cone75_rough.toml", "K_phi", 39.55}}) {
    SCOPED_TRACE(e.file);
    const auto r = granpen_in(dir, "fem " + path_of(e.file) +
                                       " --increments 2 --h-edge 0.15m --h-far 1m --json r.json --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = json_of(dir / "r.json");
    EXPECT_EQ(j["failure"].get<std::string>(), "") << j.dump();
    EXPECT_NEAR(j[e.key].get<double>(), e.value, 0.15 * e.value) << j.dump();
  }
}

// --- dem: pack, then penetrate, as the header of small.toml says --------------------------
// Packs the case `rel` into dir/pack and pushes the cone into it (dir/run); the run's output.
std::string pack_and_penetrate(const fs::path& dir, const std::string& rel) {
  const std::string c = path_of(rel);
  const auto pack = granpen_in(dir, "dem pack " + c + " -o pack --threads 1 --quiet");
  EXPECT_EQ(pack.exit_code, 0) << pack.output;
  const auto run = granpen_in(dir, "dem penetrate " + c + " --layer pack/layer.dump -o run --threads 1");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return run.output;
}

TEST(ShippedCases, SmallDemCasePacksAndPenetrates) {
  const auto dir = scratch_dir("cases_dem_small");
  EXPECT_THAT(pack_and_penetrate(dir, "dem/small.toml"), HasSubstr("final depth 4.0"));
  const Table t = read_csv(dir / "run/force_depth.csv");
  ASSERT_GT(t.rows(), 15u);  // 4 mm in 0.2 mm rows
  EXPECT_GT(t.columns[1].back(), 0.0);  // the cone is pushed up at 4 mm
  // The case as it was shipped, with the cone 0.5 mm above the free surface: a grain stood in
  // the cone's start position. Refused before the first step, naming it (was: "diverged at
  // step 0 ... likely cause: time step"). Whether a grain stands there depends on the packed
  // layer's last bits (the compiler's floating-point code), so the cone is lowered to the free
  // surface if 0.5 mm happens to clear this layer; a run that starts clear must succeed.
  std::string text = read_text_file(kCases / "dem/small.toml");
  const std::string shipped = "gap = \"2.5 mm\"";
  const auto at = text.find(shipped);
  ASSERT_NE(at, std::string::npos);
  bool refused = false;
  for (const char* gap : {"0.5 mm", "0 mm"}) {
    std::string low_text = text;
    low_text.replace(at, shipped.size(), std::string("gap = \"") + gap + "\"");
    write_file_atomic(dir / "low_cone.toml", low_text);
    const auto low = granpen_in(dir, "dem penetrate low_cone.toml --layer pack/layer.dump -o low --threads 1 --quiet");
    std::filesystem::remove_all(dir / "low");
    if (low.exit_code == 0) continue;
    refused = true;
    EXPECT_EQ(low.exit_code, 2) << low.output;
    EXPECT_EQ(line_count(low.output), 1u) << low.output;
    EXPECT_THAT(low.output, HasSubstr("the cone's start position overlaps grain id "));
    EXPECT_THAT(low.output, HasSubstr("start the cone higher: set [cone] gap = \""));
    EXPECT_THAT(low.output, ::testing::Not(HasSubstr("time step")));
    break;
  }
  // ConeStart.* test the refusal on fixed grains; here it depends on the layer this build packs.
  if (!refused) GTEST_SKIP() << "this build's packed layer leaves the cone's start clear even at gap 0";
}

TEST(ShippedCases, TinyDemCasePacksAndPenetrates) {
  const auto dir = scratch_dir("cases_dem_tiny");
  EXPECT_THAT(pack_and_penetrate(dir, "study/tiny_dem.toml"), HasSubstr("final depth 3.0"));
  EXPECT_GT(read_csv(dir / "run/force_depth.csv").rows(), 10u);
}

TEST(ShippedCases, ReposePile) {
  const auto dir = scratch_dir("cases_dem_repose");
  const auto r = granpen_in(dir, "dem repose " + path_of("dem/repose_small.toml") + " -o pile --threads 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = json_of(dir / "pile/summary.json");
  const double angle = j["angle_of_repose_deg"].get<double>();
  EXPECT_GT(angle, 15.0) << j.dump();  // header: 21.2 deg (paper: 21 deg)
  EXPECT_LT(angle, 30.0) << j.dump();
}

// --- the benchmark cases: on the shared 12 976-grain layer (outside this repository) -------
// A penetration takes minutes here; checked: the case loads, its LIGGGHTS deck is written
// (bench/vs_liggghts.sh runs it), and the cone's start position on the shared layer is clear.
TEST(ShippedCases, LiggghtsBenchmarkCases) {
  const auto dir = scratch_dir("cases_dem_bench");
  const fs::path layer_file = "/work/shared/bench/liggghts/out/layer.dump";
  for (const char* f : {"dem/liggghts_bench.toml", "dem/liggghts_bench_cdt.toml", "dem/liggghts_bench_jiang.toml",
                        "dem/liggghts_bench_jiang_wet.toml"}) {
    SCOPED_TRACE(f);
    const std::string c = path_of(f);
    // the cdt variant runs the liggghts_bench deck with `-var rollmodel cdt` (it has no export);
    // LIGGGHTS has no liquid bridge: the wet case exports its dry run, as the refusal says
    const std::string name = f;
    if (name != "dem/liggghts_bench_cdt.toml") {
      const std::string extra = name == "dem/liggghts_bench_jiang_wet.toml" ? " --drop-cohesion" : "";
      const auto r = granpen_in(dir, "dem export-liggghts " + c + " deck_" + fs::path(f).stem().string() + extra);
      ASSERT_EQ(r.exit_code, 0) << r.output;
      EXPECT_TRUE(fs::exists(dir / ("deck_" + fs::path(f).stem().string()) / "in.granpen"));
    }
    if (!fs::exists(layer_file)) continue;
    const dem::DemCase dc = dem::load_case(c);
    const dem::Layer layer = dem::read_dump(layer_file);
    const dem::Particles p = dem::particles_from_layer(layer, dc.particles.density);
    const double surface = dem::layer_stats(p, dc.box.width_x, dc.box.width_y).free_surface;
    const dem::ConeGeometry g{dc.cone.half_angle, dc.cone.radius, dc.cone.shaft_length};
    EXPECT_NO_THROW(dem::require_clear_cone_start(p, g, {0.5 * dc.box.width_x, 0.5 * dc.box.width_y, surface + dc.cone.gap},
                                                  dc.box.width_x, dc.box.width_y, dc.cone.gap, surface, c, "at the start"));
  }
}

// --- study: the benchmark study compares external curves (quick) ---------------------------
TEST(ShippedCases, LiggghtsBenchmarkStudy) {
  const auto dir = scratch_dir("cases_study_bench");
  const std::string s = path_of("study/liggghts_bench.toml");
  if (!fs::exists("/work/shared/bench/liggghts/out/force_depth_np1.csv"))
    GTEST_SKIP() << "shared benchmark curves not present";
  const auto r = granpen_in(dir, "compare " + s + " --out-dir out --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = json_of(dir / "out/study.json");
  EXPECT_EQ(j["cases"].size(), 3u);
  EXPECT_GT(j["cases"][0]["D_TS"]["mean"].get<double>(), 0.0);
}

// Not run here, and why (each is checked otherwise as said).
const std::set<std::string> kNotRun = {
    // READMEs: documentation
    "fem/README.md", "field/README.md", "study/README.md",
    // DEM studies: minutes to hours of DEM (cases/study/README.md, "runs here?"); every one
    // parses and its DEM cases load (tests/compare/shipped_studies_test.cpp), their layers
    // are packed as dem pack does (tiny_dem.toml above).
    "study/calibration.toml", "study/calibration_scaled.toml", "study/paper.toml",
    "study/paper/angular.toml", "study/paper/calibration_angular.toml",
    "study/paper/calibration_spherical.toml", "study/paper/spherical.toml",
    "study/reduced/spherical.toml", "study/reduced_spherical.toml", "study/scaled.toml",
    "study/scaled/angular.toml", "study/scaled/spherical.toml", "study/scaled_2core.toml",
    "study/scaled_2core/angular.toml", "study/scaled_2core/calibration_angular.toml",
    "study/scaled_2core/calibration_spherical.toml", "study/scaled_2core/spherical.toml",
    "study/scaled_2core_angular.toml", "study/scaled_2core_spherical.toml",
    "study/run_scaled_2core.sh",
};

TEST(ShippedCases, EveryFileIsRunOrListed) {
  for (const auto& e : fs::recursive_directory_iterator(kCases)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kCases).generic_string();
    EXPECT_TRUE(kRun.count(rel) || kNotRun.count(rel)) << "cases/" << rel << ": not run by a test, not listed in kNotRun";
  }
}

}  // namespace
}  // namespace granpen::test
