// `granpen field`: JSON summary keys, exports that open in VTK, case files, and the one-line
// error messages for bad input and bad combinations.
#include <cstdlib>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

using granpen::test::run_granpen;
using granpen::test::scratch_dir;
using ::testing::HasSubstr;

namespace {

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(FieldCli, ShieldPunchSummary) {
  const auto dir = scratch_dir("field_shield");
  const auto r = run_granpen(
      "field --geometry circle --phi 0 --cohesion 10kPa --radius 42.9mm --n 40 --convergence "
      "--json r.json --out-csv s.csv",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto js = read_json(dir / "r.json");
  for (const char* key : {"average_pressure_Pa", "force_N", "B_m", "N_c", "N_q", "N_gamma",
                          "lambda", "n", "observed_order", "folded", "version", "citations"})
    EXPECT_TRUE(js.contains(key)) << key;
  EXPECT_NEAR(js["N_c"].get<double>(), 5.69, 0.01);
  EXPECT_NEAR(js["B_m"].get<double>(), 0.0858, 1e-12);
  EXPECT_GT(js["observed_order"].get<double>(), 1.5);
  EXPECT_FALSE(js["folded"].get<bool>());
  std::ifstream csv(dir / "s.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "r_m,z_m,sigma_n_Pa,tau_Pa,sigma_z_Pa,tau_rz_Pa");
}

TEST(FieldCli, ExportsOpenInVtk) {
  if (std::system("/usr/bin/python3 -c 'import vtk' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-vtk9 not available";
  const auto dir = scratch_dir("field_vtk");
  const auto r = run_granpen(
      "field --geometry circle --phi 20deg --surcharge 1kPa --unit-weight 15kN/m3 --radius 0.05m "
      "--n 30 --out-vtu net.vtu --out-grid grid.vti --grid-n 40",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string check =
      "cd '" + dir.string() +
      "' && /usr/bin/python3 -c \"import vtk,sys\n"
      "u=vtk.vtkXMLUnstructuredGridReader(); u.SetFileName('net.vtu'); u.Update(); o=u.GetOutput()\n"
      "assert o.GetNumberOfCells()>100 and o.GetPointData().GetArray('stress_Pa').GetNumberOfComponents()==6\n"
      "assert o.GetPointData().GetArray('region').GetRange()==(0.0,2.0)\n"
      "g=vtk.vtkXMLImageDataReader(); g.SetFileName('grid.vti'); g.Update(); d=g.GetOutput()\n"
      "assert d.GetDimensions()[0]==40 and d.GetPointData().GetArray('inside').GetRange()[1]==1.0\n"
      "\"";
  EXPECT_EQ(std::system(check.c_str()), 0);
}

TEST(FieldCli, CaseFileAndOverride) {
  const auto dir = scratch_dir("field_case");
  const std::string file = std::string(GRANPEN_SOURCE_DIR) + "/cases/field/prandtl_strip.toml";
  const auto r = run_granpen("field '" + file + "' --n 8 --json out.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto js = read_json(dir / "out.json");
  EXPECT_NEAR(js["N_q"].get<double>(), 18.4011222, 1e-6);
  EXPECT_EQ(js["n"].get<int>(), 8);
}

TEST(FieldCli, BadInputIsOneLineNamingTheParameter) {
  struct Case {
    const char* args;
    const char* message;
  };
  const Case cases[] = {
      {"field --geometry strip --half-angle 45deg --phi 30deg --surcharge 1Pa --radius 1m",
       "--half-angle applies to --geometry cone only"},
      {"field --geometry cone --half-angle 30deg --wall-friction 0.9 --phi 30deg --surcharge 1Pa "
       "--radius 1m",
       "delta must be in [0, phi]"},
      {"field --phi 75deg --surcharge 1Pa --radius 1m", "friction angle phi = 75 deg must be in"},
      {"field --phi 30deg --surcharge 1Pa --radius -1mm", "radius a = -0.001 m must be"},
      {"field --geometry disk --phi 30deg --surcharge 1Pa --radius 1m", "geometry 'disk'"},
      {"field --phi 0 --radius 1m --surcharge 1Pa", "no strength"},
      {"field --geometry cone --phi 30deg --surcharge 1Pa --radius 1m", "needs --half-angle"},
  };
  for (const auto& c : cases) {
    const auto r = run_granpen(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(c.message)) << c.args;
    EXPECT_EQ(granpen::test::line_count(r.output), 1u) << r.output;
  }
}

TEST(FieldCli, FoldedNetIsReported) {
  const auto dir = scratch_dir("field_fold");
  const auto r =
      run_granpen("field --phi 40deg --surcharge 1kPa --radius 0.05m --n 30 --json f.json", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("folds"));
  const auto js = read_json(dir / "f.json");
  EXPECT_TRUE(js["folded"].get<bool>());
  EXPECT_GT(js["fold_report"]["inverted_cells"].get<int>(), 0);
}

TEST(FieldCli, FrozenNetMatchesClosedForm) {
  const auto dir = scratch_dir("field_frozen");
  const auto r = run_granpen(
      "field --geometry cone --half-angle 60deg --wall-friction 0.27 --phi 21deg --surcharge 100Pa "
      "--radius 42.9mm --n 30 --frozen-net --json z.json",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto js = read_json(dir / "z.json");
  EXPECT_LT(js["frozen_net"]["max_abs_diff_ln_A"].get<double>(), 1e-6);
  EXPECT_TRUE(js.contains("wgmalt_link"));
  EXPECT_LT(js["wgmalt_link"]["K_phi_ratio"].get<double>(), 1.0);
}

// Rough strip with weight: the curved trapped zone (fan angle beyond 90 deg) is in the JSON, the
// net exports, and the rigid zone's weight is reported.
TEST(FieldCli, RoughStripCurvedTrappedZone) {
  const auto dir = scratch_dir("field_rough_strip");
  const auto r = run_granpen(
      "field --geometry strip --base rough --phi 30deg --surcharge 1kPa --unit-weight 1kN/m3 "
      "--radius 1m --n 16 --json r.json --out-vtu net.vtu",
      dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("curved characteristic"));
  const auto js = read_json(dir / "r.json");
  EXPECT_TRUE(js["curved_trapped_zone"].get<bool>());
  EXPECT_TRUE(js["rigid_zone"].get<bool>());
  EXPECT_GT(js["fan_angle_deg"].get<double>(), 100.0);
  EXPECT_LT(js["fan_angle_deg"].get<double>(), 150.0);
  EXPECT_GT(js["rigid_zone_weight_N"].get<double>(), 0.0);
  EXPECT_FALSE(js["folded"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "net.vtu"));
}
