// `granpen fields`: a synthetic snapshot with known answers (a lattice layer under its own
// weight, a blunt cone, grains inside the slip-line stagnant cone moving with it, a heaved
// surface ring of known radius) through the command line; the VTU opens in VTK; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"
#include "core/atomic_file.hpp"
#include "dem/snapshot.hpp"

namespace granpen::test {
namespace {

constexpr double kSpacing = 2e-3, kBox = 40e-3, kU = 0.1, kRho = 2500.0, kG = 9.8;
constexpr int kLayers = 12;
constexpr double kTheta = 60.0 * std::numbers::pi / 180.0, kBeta = 30.0 * std::numbers::pi / 180.0;
constexpr double kR = 8e-3;
constexpr double kHeaveRadius = 16e-3, kHeaveDepth = 3e-3;

// Lattice layer of grains (radius s/2) with the cone Theta = 60 deg, R = 8 mm fully buried;
// grains in the slip-line stagnant cone (beta = 30 deg for phi = 30 deg) move down at U, a
// surface ring r < 16 mm, depth < 3 mm moves up at 0.2 U; vertical contacts carry the weight
// of the column above; grains touching the cone face push on it with 0.01 N each.
dem::Snapshot synthetic() {
  dem::Snapshot s;
  s.width_x = s.width_y = kBox;
  s.free_surface = kLayers * kSpacing;
  s.gravity = kG;
  s.depth = kR / std::tan(kTheta);
  s.has_cone = true;
  s.cone = {kTheta, kR, 0.0};
  s.tip = {0.5 * kBox, 0.5 * kBox, s.free_surface - s.depth};
  s.cone_velocity = {0.0, 0.0, -kU};
  s.cone_force = {0.0, 0.0, 1.0};
  s.material = "synthetic";
  s.friction_angle = 30.0 * std::numbers::pi / 180.0;
  s.packing_fraction = 0.6;
  s.grain_density = kRho;
  s.friction_cone = 0.3;
  const double rad = 0.5 * kSpacing, m = kRho * 4.0 / 3.0 * std::numbers::pi * rad * rad * rad;
  const int n = static_cast<int>(std::lround(kBox / kSpacing));
  const double z_sz_tip = kR / std::tan(kBeta);
  std::vector<std::vector<int>> column(static_cast<std::size_t>(n * n));
  for (int k = 0; k < kLayers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = (i + 0.5) * kSpacing, y = (j + 0.5) * kSpacing, z = (k + 0.5) * kSpacing;
        const double r = std::hypot(x - s.tip.x, y - s.tip.y), depth = s.free_surface - z;
        const double face = s.depth - r / std::tan(kTheta);  // depth of the cone face at r
        if (r < kR + rad && depth < face + rad / std::sin(kTheta)) continue;  // inside or cut by the cone
        double vz = 0.0;
        if (depth < (z_sz_tip - r / std::tan(kBeta)) && r < kR) vz = -kU;
        else if (r < kHeaveRadius && depth < kHeaveDepth) vz = 0.2 * kU;
        const auto me = static_cast<std::uint32_t>(s.size());
        s.id.push_back(me);
        s.x.push_back(x); s.y.push_back(y); s.z.push_back(z);
        s.vx.push_back(0.0); s.vy.push_back(0.0); s.vz.push_back(vz);
        s.radius.push_back(rad); s.mass.push_back(m);
        column[static_cast<std::size_t>(j * n + i)].push_back(static_cast<int>(me));
        if (r < kR && depth < face + 2.0 * rad && depth > face - 2.0 * rad)
          s.contacts.push_back({me, dem::SnapshotContact::kCone, {0.0, 0.0, -0.01},
                                {x, y, s.free_surface - std::max(0.0, face)}});
      }
  // vertical contacts, bottom to top in each column: force on the lower grain = weight above
  for (const auto& col : column)
    for (std::size_t q = 0; q + 1 < col.size(); ++q) {
      const auto lo = static_cast<std::uint32_t>(col[q]), hi = static_cast<std::uint32_t>(col[q + 1]);
      if (std::abs(s.z[hi] - s.z[lo] - kSpacing) > 1e-9) continue;  // a gap (the cone) between
      const double above = static_cast<double>(col.size() - q - 1) * m * kG;
      s.contacts.push_back({lo, hi, {0.0, 0.0, -above}, {s.x[lo], s.y[lo], s.z[lo] + rad}});
    }
  return s;
}

TEST(FieldsCli, SyntheticSnapshotGivesTheKnownZonesAndAVtuThatOpens) {
  const auto dir = scratch_dir("fields");
  dem::write_snapshot(dir / "snap.bin", synthetic());
  // w = s/2 resolves the lattice's stagnant cone (default w = d would blunt its tip)
  const CliResult r = run_granpen("fields snap.bin --n 30 --grid-n 41 --width 1mm -o out", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"fields.vtu", "fields_grid.vti", "cone_face.csv", "fields.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const auto js = nlohmann::json::parse(read_text_file(dir / "out" / "fields.json"));
  EXPECT_NEAR(js["coarse_graining"]["width_w_m"].get<double>(), 1e-3, 1e-12);
  // the blunt cone: slip-line stagnant cone of half-angle beta = 30 deg, tip at R cot beta
  ASSERT_TRUE(js["slip_line"]["stagnant_zone"].get<bool>());
  const double h_sl = kR / std::tan(kBeta) - kR / std::tan(kTheta);
  EXPECT_NEAR(js["stagnant_zone"]["slip_line_height_below_tip_m"].get<double>(), h_sl, 1e-9);
  // the DEM grains moving with the cone: on the lattice the ring nearest the axis (r = s/sqrt 2)
  // leaves the stagnant cone at depth R cot beta - (s/sqrt 2) cot beta; found within s/2
  const double h_lattice = h_sl - kSpacing / std::sqrt(2.0) / std::tan(kBeta);
  EXPECT_NEAR(js["stagnant_zone"]["dem_height_below_tip_m"].get<double>(), h_lattice, 0.5 * kSpacing);
  // surface: the heaved ring ends at 16 mm
  EXPECT_NEAR(js["surface_extent"]["dem_r_m"].get<double>(), kHeaveRadius, 0.5 * kSpacing);
  // every cone contact's force is in the binned traction's total
  const auto bins = js["cone_face"]["dem_p_z_bins_Pa"].get<std::vector<double>>();
  double total = 0.0;
  const double a = kR;
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double r1 = a * static_cast<double>(b) / static_cast<double>(bins.size());
    const double r2 = a * static_cast<double>(b + 1) / static_cast<double>(bins.size());
    total += bins[b] * std::numbers::pi * (r2 * r2 - r1 * r1);
  }
  EXPECT_NEAR(total, js["dem"]["cone_face_contacts_force_z_N"].get<double>(), 1e-9);
  EXPECT_GT(total, 0.0);
  // the slip-line wall traction of the CSV integrates to the net's force on its faces
  const double faces = js["cone_face"]["slip_line_faces_force_N"].get<double>();
  EXPECT_NEAR(js["cone_face"]["slip_line_integral_p_z_N"].get<double>(), faces, 1e-6 * faces);
  EXPECT_GT(faces, 0.0);

  if (std::system("/usr/bin/python3 -c 'import vtk' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-vtk9 not available";
  // lithostatic sigma_z at r = 15 mm, 12 mm deep: the lattice's pi/6 rho g z, tension positive
  // (negative) at elevation y = -12 mm (checked in VTK)
  const std::string script =
      "cd '" + (dir / "out").string() +
      "' && /usr/bin/python3 -c \"import vtk,math\n"
      "u=vtk.vtkXMLUnstructuredGridReader(); u.SetFileName('fields.vtu'); u.Update(); o=u.GetOutput()\n"
      "pd=o.GetPointData()\n"
      "names=[pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]\n"
      "need={'sl_stress_Pa':6,'sl_principal_stress_Pa':3,'dem_stress_Pa':6,'dem_principal_stress_Pa':3,"
      "'dem_velocity_m_s':3,'dem_packing_fraction':1,'sl_region':1,'dem_moving':1}\n"
      "assert all(n in names and pd.GetArray(n).GetNumberOfComponents()==c for n,c in need.items()), names\n"
      "assert o.GetNumberOfPoints()>100 and o.GetNumberOfCells()>100\n"
      "assert abs(o.GetBounds()[3])<1e-12 and o.GetBounds()[2]<0\n"
      "assert o.GetCellData().GetArray('folded') is not None\n"
      "assert o.GetFieldData().GetAbstractArray('stress_sign').GetValue(0)=='tension positive'\n"
      "g=vtk.vtkXMLImageDataReader(); g.SetFileName('fields_grid.vti'); g.Update(); d=g.GetOutput()\n"
      "nx,ny,nz=d.GetDimensions(); sz=d.GetPointData().GetArray('dem_stress_Pa')\n"
      "sp=d.GetSpacing(); org=d.GetOrigin()\n"
      "i=round((0.015-org[0])/sp[0]); j=round((-0.012-org[1])/sp[1]); y=org[1]+j*sp[1]\n"
      "v=sz.GetComponent(j*nx+i,1); ref=math.pi/6*2500*9.8*y\n"
      "assert ref<0 and abs(v/ref-1)<0.1, (v,ref)\n"
      "print('vtk ok', v, ref)\"";
  EXPECT_EQ(std::system(script.c_str()), 0);
}

TEST(FieldsCli, BadSnapshotAndBadOptionsAreRefused) {
  const auto dir = scratch_dir("fields_bad");
  {
    std::ofstream(dir / "junk.bin") << "not a snapshot at all, just text";
  }
  CliResult r = run_granpen("fields junk.bin -o out", dir);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("junk.bin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not a granpen DEM snapshot"), std::string::npos) << r.output;
  r = run_granpen("fields missing.bin -o out", dir);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  dem::write_snapshot(dir / "snap.bin", synthetic());
  r = run_granpen("fields snap.bin --width=-1mm -o out", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("coarse-graining width w"), std::string::npos) << r.output;
  r = run_granpen("fields snap.bin --moving-fraction 1.5 -o out", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("moving fraction"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "fields.json"));
}

}  // namespace
}  // namespace granpen::test
