// The sand-pile test of Fig. 3 (granpen dem repose) on a small pile, and the VTP particle file
// read back by VTK's own reader (python3-vtk9), when that is installed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>

#include <unistd.h>

#include "dem/case.hpp"
#include "dem/layer.hpp"
#include "dem/vtk_frames.hpp"
#include "dem/workflow.hpp"

namespace granpen::dem {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("granpen_repose_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

ReposeResult pile(double mu, double chi, const std::string& tag) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/repose_small.toml");
  c.contact.friction_pp = c.contact.friction_floor = mu;
  c.contact.chi = chi;
  RunControl ctl;
  ctl.threads = 1;
  ctl.out_dir = temp_dir(tag);
  return repose(c, ctl);
}

TEST(Repose, FrictionalPileIsSteeperThanFrictionlessOne) {
  const ReposeResult rough = pile(0.31, 0.04, "rough");  // SPHERICAL, Table 1
  const ReposeResult smooth = pile(0.01, 0.0, "smooth");
  constexpr double kDeg = 180.0 / std::numbers::pi;
  EXPECT_EQ(rough.poured, 300U);
  EXPECT_EQ(rough.summary["poured"], 300);
  EXPECT_GT(rough.on_disk, 20U);
  // a heap forms and stays on the disk; without friction the grains run off the rim
  EXPECT_GT(rough.on_disk, 4 * smooth.on_disk);
  EXPECT_GT(rough.angle_height * kDeg, 5.0);
  EXPECT_LT(rough.angle_height * kDeg, 35.0);
  EXPECT_GT(rough.angle_height, smooth.angle_height + 3.0 / kDeg);
  EXPECT_NEAR(std::tan(rough.angle_height) * 0.020, rough.pile_height, 1e-12);  // atan(H / R)
  EXPECT_DOUBLE_EQ(rough.summary["angle_of_repose_deg"].get<double>(), rough.angle_height * kDeg);
  EXPECT_FALSE(rough.profile.empty());
}

// The paper's SPHERICAL angle of repose is 21 deg (Fig. 3, 200 mm disk). The small pile
// (300 grains of 1.5 x SPHERICAL, 20 mm disk, raised pouring column 3.5 mm above the pile:
// cases/dem/repose_small.toml) gives 21.2 deg for its seed 11; seeds 12 and 13 give 24.5 and
// the value in docs/dem.md (bench/dem_repose_scan.sh): the tolerance +-4.5 deg covers that
// seed-to-seed scatter of a pile only ~3 grains high. With the fixed 20-40 mm column of the
// first version the same pile gave 11.4 deg (most grains bounced off the disk).
TEST(Repose, SmallSphericalPileNearPaperAngle) {
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/repose_small.toml");
  ASSERT_TRUE(c.repose.drop_height.has_value());
  RunControl ctl;
  ctl.threads = 1;
  ctl.out_dir = temp_dir("paper");
  const ReposeResult r = repose(c, ctl);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  constexpr double kPaperSpherical = 21.0;  // deg, Fig. 3 of Iikawa & Katsuragi (2024)
  constexpr double kTolerance = 4.5;        // deg, seed-to-seed scatter of the small pile
  EXPECT_NEAR(r.angle_height * kDeg, kPaperSpherical, kTolerance);
  EXPECT_GT(r.on_disk, 100U);  // the pile covers the disk (~140 grains at 21 deg)
}

TEST(Repose, PileFilesOpenInVtk) {
  const char* py = "/usr/bin/python3";
  if (std::system((std::string(py) + " -c 'import vtk' >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << "python3-vtk9 not installed";
  const auto d = temp_dir("vtk");
  Particles p;
  for (int k = 0; k < 5; ++k) p.add(k + 1, 1e-3 * (1 + k), 1e-6, {0.01 * k, 0.002, 0.003 * k});
  write_vtp(d / "p.vtp", p, VtkFrame{0.0, 0.0, 0.0, "test"});
  const std::string script =
      "import vtk,sys\n"
      "r=vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[1]); r.Update()\n"
      "o=r.GetOutput(); n=o.GetNumberOfPoints(); a=o.GetPointData().GetArray('radius_m')\n"
      "ok = n==5 and a is not None and abs(a.GetValue(4)-5e-3)<1e-12 and abs(o.GetPoint(3)[1]-0.009)<1e-12\n"
      "ok = ok and abs(o.GetPoint(3)[2]+0.002)<1e-12\n"
      "sys.exit(0 if ok else 1)\n";
  const auto sp = d / "check.py";
  { std::FILE* f = std::fopen(sp.c_str(), "w"); std::fputs(script.c_str(), f); std::fclose(f); }
  EXPECT_EQ(std::system((std::string(py) + " " + sp.string() + " " + (d / "p.vtp").string()).c_str()), 0);
}

}  // namespace
}  // namespace granpen::dem
