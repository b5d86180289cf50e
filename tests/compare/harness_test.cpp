// Study files, the harness on external reference files, and the reports.
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compare/harness.hpp"
#include "compare/report.hpp"
#include "compare/study.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace granpen::compare {
namespace {

using ::testing::HasSubstr;

std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("granpen_compare_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string error_of(const std::string& text) {
  try {
    parse_study(text, "s.toml", "/tmp");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Writes F = a * Eq.(10) + b * K_c C S_p for a case into `path` (granpen's CSV format).
void write_synthetic(const std::filesystem::path& path, const RatioInputs& in, double C, double a,
                     double b, std::size_t rows) {
  Table t;
  t.names = {"depth_m", "F_z_N"};
  t.columns.resize(2);
  const double zmax = wgmalt::burial_depth(in.cone);
  for (std::size_t i = 0; i < rows; ++i) {
    const double z = -0.5e-3 + (zmax + 0.5e-3) * static_cast<double>(i) / static_cast<double>(rows - 1);
    t.columns[0].push_back(z);
    t.columns[1].push_back(z > 0 ? a * dry_force_eq10(in, z) + b * cohesive_force(in, C, z) : 0.0);
  }
  write_csv(path, t);
}

TEST(Study, ParsesCasesWithDefaultsAndResolvesPaths) {
  const Study s = parse_study(R"(
[study]
name = "t"
window_fraction = 0.5
slipline_n = 30
[cases.a]
material = "angular"
half_angle = "45 deg"
radius = "42.9 mm"
reference = ["d.csv", "w1.csv", "w2.csv", "w3.csv"]
[cases.b]
material = "spherical"
half_angle = "15 deg"
radius = "28.6 mm"
cohesion = ["0 Pa", "0.4 kPa"]
dem_case = "../dem/small.toml"
)", "s.toml", "/base/study");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.name, "t");
  EXPECT_DOUBLE_EQ(s.window_fraction, 0.5);
  EXPECT_EQ(s.slipline_n, 30u);
  const StudyCase& a = s.cases[0];
  EXPECT_EQ(a.cohesion, (std::vector<double>{0.0, 49.0, 490.0, 2100.0}));  // Table 1, ANGULAR
  EXPECT_NEAR(a.cone.half_angle, 45.0 * kDegree, 1e-15);
  EXPECT_EQ(a.references[1], std::filesystem::path("/base/study/w1.csv"));
  EXPECT_EQ(*s.cases[1].dem_case, std::filesystem::path("/base/dem/small.toml"));
  EXPECT_EQ(s.cases[1].cohesion, (std::vector<double>{0.0, 400.0}));
}

TEST(Study, ErrorsNameTheCaseAndTheKey) {
  const std::string head = "[cases.x]\nmaterial = \"angular\"\nhalf_angle = \"30 deg\"\nradius = \"10 mm\"\n";
  EXPECT_THAT(error_of(head), HasSubstr("needs dem_case"));
  EXPECT_THAT(error_of(head + "reference = [\"a.csv\"]\n"), HasSubstr("1 reference files for 4 cohesion values"));
  EXPECT_THAT(error_of(head + "cohesion = [\"49 Pa\"]\nreference = [\"a.csv\"]\n"),
              HasSubstr("first cohesion value must be 0 Pa"));
  EXPECT_THAT(error_of(head + "dem_case = \"c.toml\"\nreference = [\"a.csv\"]\n"), HasSubstr("not both"));
  EXPECT_THAT(error_of(head + "radus = 3\n"), HasSubstr("radius"));  // did-you-mean
  EXPECT_THAT(error_of("[cases.x]\nmaterial = \"angular\"\nhalf_angle = \"95 deg\"\nradius = \"10 mm\"\n"),
              HasSubstr("cases.x.half_angle' in s.toml) = 95 deg must be in (0, 90) deg"));
  EXPECT_THAT(error_of("[study]\nname = \"e\"\n"), HasSubstr("the study is empty"));
}

TEST(Harness, SyntheticReferencesGiveTheirFactorsBack) {
  const auto dir = scratch("synthetic");
  StudyCase c;
  c.name = "ang45";
  c.material = load_material("angular");
  c.cone = {45.0 * kDegree, 42.9e-3};
  c.cohesion = {0.0, 490.0, 2100.0};
  wgmalt::Layer layer{c.material.friction_angle, c.material.density, c.material.packing_fraction, 0.0,
                      kPaperGravity};
  const RatioInputs in = closed_form_inputs(c.cone, layer);
  write_synthetic(dir / "dry.csv", in, 0.0, 1.3, 0.0, 200);
  write_synthetic(dir / "w1.csv", in, 490.0, 1.3, 0.7, 200);
  write_synthetic(dir / "w2.csv", in, 2100.0, 1.3, 0.9, 200);
  c.references = {dir / "dry.csv", dir / "w1.csv", dir / "w2.csv"};
  Study s;
  s.name = "synthetic";
  s.slipline_n = 30;
  s.cases = {c};
  HarnessControl ctl;
  ctl.out_dir = dir / "out";
  const StudyResult r = run_study(s, ctl);
  ASSERT_EQ(r.cases.size(), 1u);
  const CaseResult& cr = r.cases[0];
  ASSERT_TRUE(cr.d_ts && cr.d_malt);
  EXPECT_NEAR(cr.d_ts->mean, 1.3, 1e-10);
  EXPECT_NEAR(cr.d_malt->mean, 1.3 * in.f_theta, 1e-9);
  ASSERT_TRUE(cr.runs[1].d_lb && cr.runs[2].d_lb);
  EXPECT_NEAR(cr.runs[1].d_lb->mean, 0.7, 1e-9);  // same grid: the difference is exact
  EXPECT_NEAR(cr.runs[2].d_lb->mean, 0.9, 1e-9);
  ASSERT_TRUE(cr.runs[0].fit && cr.runs[1].fit_f_c);
  EXPECT_NEAR(cr.runs[0].fit->exponent, 3.0, 1e-9);   // F_dry ~ z^3 before burial
  EXPECT_NEAR(cr.runs[1].fit_f_c->exponent, 2.0, 1e-9);  // F_C ~ z^2
  EXPECT_GT(cr.runs[2].fit->exponent, 2.0);  // F_wet between the two
  EXPECT_LT(cr.runs[2].fit->exponent, 3.0);
  ASSERT_TRUE(cr.slipline.has_value()) << cr.slipline_error;
  EXPECT_GT(cr.slipline->K_phi, 1.0);
  // Beside the smooth net, the rough one with the material's mu_og (0.30 for ANGULAR): the
  // same as computing it directly. Theta = 45 deg > beta = 30 deg: the net rides on the
  // stagnant zone, not on the face, so the face friction changes nothing; on a sharp cone
  // (15 deg, no stagnant zone) a rougher face needs more force.
  EXPECT_DOUBLE_EQ(cr.rough_wall_friction, 0.30);
  ASSERT_TRUE(cr.slipline_rough.has_value()) << cr.slipline_rough_error;
  const SliplineCoefficients direct = slipline_coefficients(c.cone, c.material.friction_angle, 0.30, 30);
  EXPECT_DOUBLE_EQ(cr.slipline_rough->K_phi, direct.K_phi);
  EXPECT_DOUBLE_EQ(cr.slipline_rough->K_c, direct.K_c);
  ASSERT_TRUE(cr.slipline->stagnant_zone);
  EXPECT_DOUBLE_EQ(cr.slipline_rough->K_phi, cr.slipline->K_phi);
  const wgmalt::Cone sharp{15.0 * kDegree, 28.6e-3};
  EXPECT_GT(slipline_coefficients(sharp, c.material.friction_angle, 0.30, 30).K_phi,
            slipline_coefficients(sharp, c.material.friction_angle, 0.0, 30).K_phi);

  const ReportFiles f = write_reports(r, dir / "out");
  const auto j = nlohmann::json::parse(read_text_file(f.json));
  EXPECT_NEAR(j["cases"][0]["D_TS"]["mean"].get<double>(), 1.3, 1e-10);
  EXPECT_TRUE(j.contains("version"));
  EXPECT_EQ(j["citations"][0]["key"], "iikawa2024");
  const std::string html = read_text_file(f.html);
  EXPECT_THAT(html, HasSubstr("<svg"));
  EXPECT_THAT(html, HasSubstr("Fig. 9 analogue"));
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);  // self-contained
  EXPECT_EQ(f.plots.size(), 1u + 1u + 2u + 1u + 2u);     // figs 4, 5, 8 (x2), 9, 10 (x2)
  EXPECT_THAT(read_text_file(f.markdown), HasSubstr("| 490 |"));
  EXPECT_THAT(read_text_file(f.markdown), HasSubstr("K_c slip line (mu_og)"));
  EXPECT_NEAR(j["cases"][0]["slipline_mu_og"]["K_phi"].get<double>(), direct.K_phi, 1e-12);
  EXPECT_THAT(read_text_file(f.coefficients_csv), HasSubstr(",K_phi_slipline_mu_og,K_c_slipline_mu_og\n"));
  const Table series = read_csv(dir / "out" / "series" / "ang45_C490_F_C.csv");
  EXPECT_EQ(series.names[1], "F_C_N");
}

TEST(Harness, AnalyseNeedsTheDryRunFirst) {
  StudyCase c;
  c.name = "x";
  c.material = load_material("spherical");
  c.cone = {30.0 * kDegree, 12e-3};
  RunResult wet;
  wet.cohesion = 96.0;
  EXPECT_THROW(analyse_case(c, {wet}, 0.8, std::nullopt), InputError);
}

TEST(Harness, StableHashIsFnv1a) {
  EXPECT_EQ(stable_hash(""), "cbf29ce484222325");
  EXPECT_EQ(stable_hash("a"), "af63dc4c8601ec8c");
}

}  // namespace
}  // namespace granpen::compare
