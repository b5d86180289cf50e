// The LIGGGHTS export (dem/liggghts_export.hpp, `granpen dem export-liggghts`): the cone STL's
// geometry, the deck's mapping of the case, the refusals, and the round trip: export a tiny
// case, run it with the Debian `liggghts` (1 rank), import its force file with the harness's
// reader (skipped only when `liggghts` is not installed).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli/cli_run.hpp"
#include "compare/reference_io.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/case.hpp"
#include "dem/liggghts_export.hpp"

namespace granpen::dem {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kTiny =
    std::filesystem::path(GRANPEN_SOURCE_DIR) / "cases/study/tiny_dem.toml";

struct Facet {
  double n[3];
  double v[3][3];
};

std::vector<Facet> parse_stl(const std::string& text) {
  std::istringstream in(text);
  std::vector<Facet> out;
  std::string word;
  while (in >> word) {
    if (word != "facet") continue;
    Facet f{};
    in >> word >> f.n[0] >> f.n[1] >> f.n[2];  // "normal nx ny nz"
    in >> word >> word;                         // "outer loop"
    for (auto& v : f.v) in >> word >> v[0] >> v[1] >> v[2];
    out.push_back(f);
  }
  return out;
}

TEST(LiggghtsExport, JiangRollingSpringMapsToFactor0907) {
  // 0.25 (chi r*)^2 k_n = f k_n (0.525 chi)^2 r*^2  =>  f = 0.25 / 0.275625
  EXPECT_NEAR(jiang_stiffness_factor(), 0.907029, 1e-6);
}

TEST(LiggghtsExport, ConeStlIsTheConeWithOutwardNormals) {
  ConeSpec cone;
  cone.half_angle = 30.0 * std::numbers::pi / 180.0;
  cone.radius = 0.012;
  const std::size_t n = 48;
  const auto facets = parse_stl(cone_stl(cone, n));
  ASSERT_EQ(facets.size(), 2 * n);  // side and cap
  const double h = cone.radius / std::tan(cone.half_angle);
  double area_side = 0.0;
  for (const auto& f : facets) {
    const double len = std::hypot(f.n[0], f.n[1], f.n[2]);
    EXPECT_NEAR(len, 1.0, 1e-8);
    double cx = 0, cy = 0;
    for (const auto& v : f.v) {
      const double r = std::hypot(v[0], v[1]);
      EXPECT_LE(r, cone.radius * (1 + 1e-9));
      if (v[2] < h * 1e-9) {
        EXPECT_NEAR(r, 0.0, 1e-12);  // the tip
      } else {
        EXPECT_NEAR(v[2], h, 1e-12) << "a vertex between tip and rim";
      }
      cx += v[0] / 3;
      cy += v[1] / 3;
    }
    if (f.n[2] > 0.99) {
      for (const auto& v : f.v) EXPECT_NEAR(v[2], h, 1e-12);  // the cap
      continue;
    }
    // side facet: normal points away from the axis and down, at Theta from the horizontal
    EXPECT_GT(f.n[0] * cx + f.n[1] * cy, 0.0);
    EXPECT_NEAR(f.n[2], -std::sin(cone.half_angle), 2e-3);
    const double a[3] = {f.v[1][0] - f.v[0][0], f.v[1][1] - f.v[0][1], f.v[1][2] - f.v[0][2]};
    const double b[3] = {f.v[2][0] - f.v[0][0], f.v[2][1] - f.v[0][1], f.v[2][2] - f.v[0][2]};
    area_side += 0.5 * std::hypot(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                  a[0] * b[1] - a[1] * b[0]);
  }
  // lateral area of the cone pi R L; the inscribed 48-gon is within 0.3 % of it
  const double exact = std::numbers::pi * cone.radius * std::hypot(cone.radius, h);
  EXPECT_NEAR(area_side / exact, 1.0, 3e-3);
  cone.shaft_length = 0.006;
  EXPECT_EQ(parse_stl(cone_stl(cone, n)).size(), 4 * n);  // + the shaft's two per segment
  EXPECT_THROW(cone_stl(cone, 3), InputError);
}

TEST(LiggghtsExport, DeckMapsTheCase) {
  const DemCase c = load_case(kTiny);
  const LiggghtsDeck d = liggghts_deck(c);
  for (const char* s :
       {"boundary        p p f", "create_box      3 domain",
        "pair_style      gran model hertz tangential history rolling_friction epsd3",
        "primitive type 3 zplane 0.0", "fix ins all insert/pack", "delete_atoms    region top",
        "fix cone all mesh/surface/stress file cone.stl", "fix movecone all move/mesh mesh cone linear",
        "file force_depth.txt", "clear", "read_restart    pack.restart",
        "mpirun -np N liggghts -in in.granpen", "no twisting resistance"})
    EXPECT_THAT(d.input, HasSubstr(s)) << s;
  EXPECT_THAT(d.input, HasSubstr("variable        Lx equal 0.024\n"));
  EXPECT_THAT(d.input, HasSubstr("variable        Hlay equal 0.01 "));
  char dt[40];
  std::snprintf(dt, sizeof dt, "timestep        %.10g\n", c.run.timestep);
  EXPECT_THAT(d.input, HasSubstr(dt));
  // cone friction mu_og = 0.27 (SPHERICAL) between types 1 and 2 in the material stage
  EXPECT_THAT(d.input, HasSubstr("coefficientFriction peratomtypepair 3 0.31 0.27 0.31 0.27 0.27 0.27 0.31 0.27 0.27"));
  // packing stage: mu = 0.30 everywhere, no rolling limit (chi = 0)
  EXPECT_THAT(d.input, HasSubstr("coefficientFriction peratomtypepair 3 0.3 0.3 0.3"));
  // Jiang rolling -> epsd3 mu_r = 0.525 chi = 0.021 for SPHERICAL
  EXPECT_THAT(d.input, HasSubstr("coefficientRollingFriction peratomtypepair 3 0.021 "));
  const double travel = c.cone.gap + c.cone.final_depth();
  EXPECT_EQ(d.penetration_steps, static_cast<long long>(std::ceil(travel / (c.cone.speed * c.run.timestep))));
  EXPECT_GT(d.inserted, 100u);
}

TEST(LiggghtsExport, WetCaseRefusedUnlessDropped) {
  DemCase c = load_case(kTiny);
  c.contact.cohesion = 490.0;
  try {
    (void)liggghts_deck(c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("contact.cohesion = 490 Pa"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("--drop-cohesion"));
  }
  LiggghtsExportOptions o;
  o.drop_cohesion = true;
  EXPECT_THAT(liggghts_deck(c, o).input, HasSubstr("runs the DRY case"));
}

TEST(LiggghtsExport, CliWritesDeckAndRefusesBadInput) {
  const auto dir = test::scratch_dir("export_liggghts_cli");
  auto r = test::run_granpen("dem export-liggghts '" + kTiny.string() + "' deck --segments 40", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("mpirun -np N liggghts -in in.granpen"));
  EXPECT_EQ(parse_stl(read_text_file(dir / "deck/cone.stl")).size(), 80u);
  r = test::run_granpen("dem export-liggghts '" + kTiny.string() + "' deck --segments 2", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("--segments = 2 must be in [8, 4096]"));
  EXPECT_EQ(test::line_count(r.output), 1u) << r.output;
  r = test::run_granpen("dem export-liggghts missing.toml deck", dir);
  EXPECT_EQ(r.exit_code, 3);
}

bool have_liggghts() { return std::system("command -v liggghts > /dev/null 2>&1") == 0; }

// Export the tiny case (about 230 grains), run it with LIGGGHTS on 1 rank, import the force.
TEST(LiggghtsExport, RoundTripThroughLiggghts) {
  if (!have_liggghts()) GTEST_SKIP() << "liggghts not installed (Debian package liggghts)";
  const auto dir = test::scratch_dir("export_liggghts_run");
  auto r = test::run_granpen("dem export-liggghts '" + kTiny.string() + "' deck", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto deck = dir / "deck";
  // Screen output goes to run.out, not `-screen none`: with it LIGGGHTS 3.8.0 (Debian) crashes
  // in insert/pack (it writes to the absent screen).
  const std::string cmd = "cd '" + deck.string() +
                          "' && OMP_NUM_THREADS=1 liggghts -in in.granpen -echo none "
                          "-log log.liggghts > run.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text_file(deck / "log.liggghts");
  const auto log = read_text_file(deck / "log.liggghts");
  EXPECT_THAT(log, HasSubstr("GRANPEN: cone stage done"));
  EXPECT_THAT(log, ::testing::Not(HasSubstr("GRANPEN WARNING")));
  const compare::Series s = compare::read_reference(deck / kLiggghtsForceFile);
  const DemCase c = load_case(kTiny);
  const double travel = c.cone.gap + c.cone.final_depth();
  ASSERT_GE(s.depth.size(), static_cast<std::size_t>(0.9 * travel / c.run.force_interval));
  for (std::size_t i = 1; i < s.depth.size(); ++i) ASSERT_GT(s.depth[i], s.depth[i - 1]) << i;
  // rows are interval means and the last partial interval is not written: within 1.5 rows
  EXPECT_NEAR(s.depth.back(), c.cone.final_depth(), 1.5 * c.run.force_interval);
  // Once the cone is in (the last third of the stroke), the layer pushes it up.
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.depth.size(); ++i)
    if (s.depth[i] > 2.0 * c.cone.final_depth() / 3.0) {
      sum += s.force[i];
      ++n;
    }
  ASSERT_GT(n, 3u);
  EXPECT_GT(sum / static_cast<double>(n), 0.0);
  EXPECT_GT(s.force.back(), 0.0);
}

}  // namespace
}  // namespace granpen::dem
