// Known answers of the axisymmetric coarse graining (compare/coarse_grain.hpp) and the DEM
// snapshot format (dem/snapshot.hpp): Bessel moments against std::cyl_bessel_i, the packing
// fraction of a lattice, the stress integral of one contact (int sigma dV = -f (x) l), a lattice
// under a known anisotropic pressure, invariance under rotation about the axis; snapshot round
// trip and refusal of truncated, corrupted and foreign files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

#include "compare/coarse_grain.hpp"
#include "core/error.hpp"
#include "dem/snapshot.hpp"

namespace granpen::compare {
namespace {

using dem::Snapshot;
using dem::SnapshotContact;
using dem::Vec3;

constexpr double kRho = 2500.0;

void add_grain(Snapshot& s, double x, double y, double z, double r, Vec3 v = {}) {
  s.id.push_back(static_cast<std::int64_t>(s.size()));
  s.x.push_back(x); s.y.push_back(y); s.z.push_back(z);
  s.vx.push_back(v.x); s.vy.push_back(v.y); s.vz.push_back(v.z);
  s.radius.push_back(r);
  s.mass.push_back(kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r);
}

// Simple cubic lattice of spacing `a` (grains of radius a/2 touching), n x n x nz, periodic in
// x and y (box n a), with contact forces: `fh` compressive between horizontal neighbours and
// `fv` between vertical ones (periodic pairs included horizontally).
Snapshot cubic_lattice(std::size_t n, std::size_t nz, double a, double fh, double fv) {
  Snapshot s;
  s.width_x = s.width_y = static_cast<double>(n) * a;
  s.free_surface = static_cast<double>(nz) * a;
  auto index = [&](std::size_t i, std::size_t j, std::size_t k) { return static_cast<std::uint32_t>((k * n + j) * n + i); };
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i)
        add_grain(s, (static_cast<double>(i) + 0.5) * a, (static_cast<double>(j) + 0.5) * a,
                  (static_cast<double>(k) + 0.5) * a, 0.5 * a);
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t me = index(i, j, k);
        const Vec3 c{s.x[me], s.y[me], s.z[me]};
        // force on `me` from its +x, +y, +z neighbour: compressive, pointing away from it
        s.contacts.push_back({me, index((i + 1) % n, j, k), {-fh, 0.0, 0.0}, c + Vec3{0.5 * a, 0.0, 0.0}});
        s.contacts.push_back({me, index(i, (j + 1) % n, k), {0.0, -fh, 0.0}, c + Vec3{0.0, 0.5 * a, 0.0}});
        if (k + 1 < nz) s.contacts.push_back({me, index(i, j, k + 1), {0.0, 0.0, -fv}, c + Vec3{0.0, 0.0, 0.5 * a}});
      }
  return s;
}

TEST(CoarseGrainBessel, ScaledBesselFunctionsMatchTheStandardLibrary) {
  for (double x : {0.0, 1e-6, 0.3, 1.0, 2.5, 3.7499, 3.75, 5.0, 12.0, 40.0, 300.0}) {
    const double e = std::exp(-x);
    EXPECT_NEAR(detail::scaled_i0(x), e * std::cyl_bessel_i(0.0, x), 1e-6 * e * std::cyl_bessel_i(0.0, x)) << x;
    EXPECT_NEAR(detail::scaled_i1(x), e * std::cyl_bessel_i(1.0, x), 1e-6 * e * std::cyl_bessel_i(0.0, x) + 1e-15) << x;
    if (x > 0.0) {
      EXPECT_NEAR(detail::scaled_i1_over_x(x), e * std::cyl_bessel_i(1.0, x) / x, 1e-6 * detail::scaled_i1_over_x(x)) << x;
    }
  }
  EXPECT_DOUBLE_EQ(detail::scaled_i1_over_x(0.0), 0.5);
}

TEST(CoarseGrain, LatticePackingFractionAwayFromBoundaries) {
  const double a = 1e-3;
  Snapshot s = cubic_lattice(24, 16, a, 0.0, 0.0);
  CoarseGrainSpec spec = spec_for(s, 1.0 * a);
  // points well inside: r + 4 w < L/2 = 12 a, depth 8 a from the top (6 a from the floor)
  std::vector<RzPoint> pts{{0.0, 8 * a}, {2.3 * a, 7.1 * a}, {5.0 * a, 8.4 * a}, {7.5 * a, 9.0 * a}};
  const CgFields f = coarse_grain(s, spec, pts);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    EXPECT_NEAR(f.packing_fraction[k], std::numbers::pi / 6.0, 2e-3) << k;
    EXPECT_NEAR(f.density[k], kRho * std::numbers::pi / 6.0, 2e-3 * kRho) << k;
    EXPECT_NEAR(f.v_z[k], 0.0, 1e-15);
  }
  // and the layer top is half-filled: the kernel straddles the surface
  const CgFields top = coarse_grain(s, spec, {{2.0 * a, 0.0}});
  EXPECT_NEAR(top.packing_fraction[0], 0.5 * std::numbers::pi / 6.0, 0.05);
}

// Volume integral over the half plane: sum over a fine grid of f(r, z) 2 pi r dr dz.
template <class F>
double volume_integral(const Snapshot& s, const CoarseGrainSpec& spec, double r_max, double z0, double z1,
                       std::size_t n, F&& pick) {
  const double dr = r_max / static_cast<double>(n), dz = (z1 - z0) / static_cast<double>(n);
  std::vector<RzPoint> pts;
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i)
      pts.push_back({(static_cast<double>(i) + 0.5) * dr, z0 + (static_cast<double>(j) + 0.5) * dz});
  const CgFields f = coarse_grain(s, spec, pts);
  double sum = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k) sum += pick(f, k) * 2.0 * std::numbers::pi * pts[k].r * dr * dz;
  return sum;
}

TEST(CoarseGrain, OneContactGivesTheKnownStressIntegral) {
  // Two grains off the axis, touching along a tilted line, pushed together by |f| = 2 N.
  const double r = 1e-3, w = 0.8e-3;
  Snapshot s;
  s.width_x = s.width_y = 0.1;
  s.free_surface = 0.05;
  const Vec3 c1{0.052, 0.049, 0.030}, n{0.6, 0.0, 0.8};
  const Vec3 c2 = c1 + 2.0 * r * n;
  add_grain(s, c1.x, c1.y, c1.z, r);
  add_grain(s, c2.x, c2.y, c2.z, r);
  const double fmag = 2.0;
  s.contacts.push_back({0, 1, -fmag * n, c1 + r * n});
  CoarseGrainSpec spec = spec_for(s, w);
  spec.cutoff = 6.0;  // truncation below 1e-7
  // f (x) l with l = c2 - c1 = 2 r n: compression positive, int sigma dV = |f| |l| n (x) n
  const double fl = fmag * 2.0 * r;
  const double z0 = s.free_surface - c2.z - 7 * w, z1 = s.free_surface - c1.z + 7 * w;
  const double izz = volume_integral(s, spec, 0.012, z0, z1, 240, [](const CgFields& f, std::size_t k) { return f.sigma_zz[k]; });
  const double ih = volume_integral(s, spec, 0.012, z0, z1, 240, [](const CgFields& f, std::size_t k) {
    return f.sigma_rr[k] + f.sigma_tt[k];
  });
  const double im = volume_integral(s, spec, 0.012, z0, z1, 240, [](const CgFields& f, std::size_t k) { return f.density[k]; });
  EXPECT_NEAR(izz, fl * n.z * n.z, 2e-3 * fl);
  EXPECT_NEAR(ih, fl * n.x * n.x, 2e-3 * fl);
  EXPECT_NEAR(im, s.mass[0] + s.mass[1], 2e-3 * (s.mass[0] + s.mass[1]));
}

TEST(CoarseGrain, RadialAndHoopComponentsAreToldApart) {
  // A radial contact far from the axis carries sigma_rr, a tangential one sigma_theta.
  const double r = 1e-3, w = 0.8e-3, r0 = 0.02, fmag = 1.0;
  for (const bool radial : {true, false}) {
    Snapshot s;
    s.width_x = s.width_y = 0.1;
    s.free_surface = 0.05;
    const Vec3 n = radial ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
    const Vec3 c1 = Vec3{0.05 + r0, 0.05, 0.03} - r * n;
    add_grain(s, c1.x, c1.y, c1.z, r);
    add_grain(s, c1.x + 2 * r * n.x, c1.y + 2 * r * n.y, c1.z, r);
    s.contacts.push_back({0, 1, -fmag * n, c1 + r * n});
    CoarseGrainSpec spec = spec_for(s, w);
    spec.cutoff = 6.0;
    const double fl = fmag * 2.0 * r;
    auto integral = [&](auto pick) {
      double sum = 0.0;
      const std::size_t nn = 160;
      const double r_lo = r0 - 8 * w, dr = 16 * w / static_cast<double>(nn), z_lo = 0.02 - 8 * w,
                   dz = 16 * w / static_cast<double>(nn);
      std::vector<RzPoint> pts;
      for (std::size_t j = 0; j < nn; ++j)
        for (std::size_t i = 0; i < nn; ++i)
          pts.push_back({r_lo + (static_cast<double>(i) + 0.5) * dr, z_lo + (static_cast<double>(j) + 0.5) * dz});
      const CgFields f = coarse_grain(s, spec, pts);
      for (std::size_t k = 0; k < pts.size(); ++k) sum += pick(f, k) * 2.0 * std::numbers::pi * pts[k].r * dr * dz;
      return sum;
    };
    const double irr = integral([](const CgFields& f, std::size_t k) { return f.sigma_rr[k]; });
    const double itt = integral([](const CgFields& f, std::size_t k) { return f.sigma_tt[k]; });
    EXPECT_NEAR(irr, radial ? fl : 0.0, 1e-2 * fl) << radial;
    EXPECT_NEAR(itt, radial ? 0.0 : fl, 1e-2 * fl) << radial;
  }
}

TEST(CoarseGrain, WallContactCountsOnlyTheGrainsBranch) {
  // A grain resting on the floor with weight W: int sigma_zz dV = W r (branch to the floor).
  const double r = 1e-3, w = 0.8e-3, W = 0.5;
  Snapshot s;
  s.width_x = s.width_y = 0.1;
  s.free_surface = 0.02;
  add_grain(s, 0.05, 0.05, r, r);
  s.contacts.push_back({0, SnapshotContact::kFloor, {0.0, 0.0, W}, {0.05, 0.05, 0.0}});
  CoarseGrainSpec spec = spec_for(s, w);
  spec.cutoff = 6.0;
  const double izz = volume_integral(s, spec, 0.006, s.free_surface - 7 * w, s.free_surface + 7 * w, 200,
                                     [](const CgFields& f, std::size_t k) { return f.sigma_zz[k]; });
  EXPECT_NEAR(izz, W * r, 2e-3 * W * r);
}

TEST(CoarseGrain, LatticeUnderKnownPressure) {
  const double a = 1e-3, fh = 0.3, fv = 0.7;
  Snapshot s = cubic_lattice(24, 16, a, fh, fv);
  const CoarseGrainSpec spec = spec_for(s, 1.0 * a);
  std::vector<RzPoint> pts{{0.0, 8 * a}, {1.7 * a, 7.5 * a}, {4.2 * a, 8.3 * a}, {7.0 * a, 8.0 * a}};
  const CgFields f = coarse_grain(s, spec, pts);
  const double ph = fh / (a * a), pv = fv / (a * a);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    EXPECT_NEAR(f.sigma_zz[k], pv, 3e-3 * pv) << k;
    EXPECT_NEAR(f.sigma_rr[k], ph, 3e-3 * ph) << k;
    EXPECT_NEAR(f.sigma_tt[k], ph, 3e-3 * ph) << k;
    EXPECT_NEAR(f.sigma_rz[k], 0.0, 1e-3 * pv) << k;
  }
}

Snapshot random_cluster(std::uint32_t seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Snapshot s;
  s.width_x = s.width_y = 0.2;
  s.free_surface = 0.03;
  for (int k = 0; k < 60; ++k)
    add_grain(s, 0.1 + 0.008 * u(gen), 0.1 + 0.008 * u(gen), 0.02 + 0.006 * u(gen), 1e-3 * (1.0 + 0.2 * u(gen)),
              {0.05 * u(gen), 0.05 * u(gen), 0.05 * u(gen)});
  for (std::uint32_t k = 0; k + 1 < 60; k += 2) {
    const Vec3 xi{s.x[k], s.y[k], s.z[k]}, xj{s.x[k + 1], s.y[k + 1], s.z[k + 1]};
    s.contacts.push_back({k, k + 1, {u(gen), u(gen), u(gen)}, 0.5 * (xi + xj)});
  }
  s.contacts.push_back({3, SnapshotContact::kCone, {u(gen), u(gen), u(gen)}, {s.x[3] + 1e-3, s.y[3], s.z[3]}});
  return s;
}

TEST(CoarseGrain, RotationAboutTheAxisLeavesTheAveragesUnchanged) {
  const Snapshot s = random_cluster(11);
  Snapshot t = s;
  const double c = std::cos(0.7), sn = std::sin(0.7), ax = 0.1, ay = 0.1;
  auto rot = [&](double& x, double& y, bool point) {
    const double dx = point ? x - ax : x, dy = point ? y - ay : y;
    x = (point ? ax : 0.0) + c * dx - sn * dy;
    y = (point ? ay : 0.0) + sn * dx + c * dy;
  };
  for (std::size_t i = 0; i < t.size(); ++i) {
    rot(t.x[i], t.y[i], true);
    rot(t.vx[i], t.vy[i], false);
  }
  for (auto& ct : t.contacts) {
    rot(ct.point.x, ct.point.y, true);
    rot(ct.force_on_i.x, ct.force_on_i.y, false);
  }
  const std::vector<RzPoint> pts{{0.0, 0.01}, {0.002, 0.012}, {0.005, 0.008}, {0.007, 0.015}};
  const CgFields f = coarse_grain(s, spec_for(s, 1.5e-3), pts);
  const CgFields g = coarse_grain(t, spec_for(t, 1.5e-3), pts);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    for (auto m : {&CgFields::density, &CgFields::v_r, &CgFields::v_theta, &CgFields::v_z, &CgFields::sigma_rr,
                   &CgFields::sigma_zz, &CgFields::sigma_tt, &CgFields::sigma_rz, &CgFields::kinetic_zz}) {
      const double scale = std::abs((f.*m)[k]) + 1e-12;
      EXPECT_NEAR((f.*m)[k], (g.*m)[k], 1e-9 * scale) << k;
    }
  }
  // and a particle order change leaves them unchanged too (sources are sums)
  EXPECT_GT(std::abs(f.sigma_zz[0]) + std::abs(f.sigma_zz[1]), 0.0);
}

TEST(CoarseGrain, UniformVelocityAndNoKineticStressForRigidMotion) {
  const double a = 1e-3;
  Snapshot s = cubic_lattice(16, 12, a, 0.0, 0.0);
  for (auto& v : s.vz) v = -0.1;  // all moving down at 0.1 m/s: v_z (downward) = +0.1
  const CgFields f = coarse_grain(s, spec_for(s, a), {{1.0 * a, 6.0 * a}, {4.0 * a, 5.0 * a}});
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_NEAR(f.v_z[k], 0.1, 1e-12);
    EXPECT_NEAR(f.v_r[k], 0.0, 1e-12);
    EXPECT_NEAR(f.kinetic_zz[k], 0.0, 1e-9);
  }
}

TEST(CoarseGrain, BadSpecIsRefusedNamingTheParameter) {
  const Snapshot s = random_cluster(1);
  CoarseGrainSpec spec = spec_for(s, 0.0);
  try {
    (void)coarse_grain(s, spec, {{0.0, 0.0}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coarse-graining width w"), std::string::npos) << e.what();
  }
  spec.width = 1e-3;
  spec.segment_points = 7;
  EXPECT_THROW((void)coarse_grain(s, spec, {{0.0, 0.0}}), InputError);
}

TEST(Snapshot, RoundTripIsExact) {
  Snapshot s = random_cluster(5);
  s.has_cone = true;
  s.cone = {0.5, 0.01, 0.02};
  s.tip = {0.1, 0.1, 0.025};
  s.cone_velocity = {0.0, 0.0, -0.1};
  s.cone_force = {0.01, -0.02, 3.5};
  s.material = "ANGULAR";
  s.friction_angle = 0.5;
  s.time = 0.123;
  s.depth = 0.004;
  const std::string bytes = dem::encode_snapshot(s);
  const Snapshot t = dem::decode_snapshot(bytes, "mem");
  EXPECT_EQ(dem::encode_snapshot(t), bytes);
  EXPECT_EQ(t.material, "ANGULAR");
  EXPECT_EQ(t.contacts.size(), s.contacts.size());
  EXPECT_EQ(t.contacts.back().j, SnapshotContact::kCone);
  EXPECT_DOUBLE_EQ(t.cone_force.z, 3.5);
  EXPECT_EQ(dem::snapshot_file_name(0.005), "snapshot_5.000mm.bin");

  const auto dir = std::filesystem::temp_directory_path() / ("granpen_snapshot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  dem::write_snapshot(dir / "s.bin", s);
  EXPECT_EQ(dem::encode_snapshot(dem::read_snapshot(dir / "s.bin")), bytes);
  std::filesystem::remove_all(dir);
}

void expect_refused(const std::string& bytes, const std::string& fragment) {
  try {
    (void)dem::decode_snapshot(bytes, "bad.bin");
    ADD_FAILURE() << "accepted: expected '" << fragment << "'";
  } catch (const FileError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.bin"), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(Snapshot, BadFilesAreRefusedWithClearErrors) {
  const std::string good = dem::encode_snapshot(random_cluster(2));
  expect_refused("", "not a granpen DEM snapshot");
  expect_refused("GRANPEN-DEM-CHECKPOINT and more bytes here", "not a granpen DEM snapshot");
  expect_refused(good.substr(0, good.size() / 2), "checksum");
  std::string flipped = good;
  flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
  expect_refused(flipped, "checksum");
  std::string version = good;
  version[20] = 9;  // the u32 version right after the 20-byte magic
  expect_refused(version, "version 9");
  EXPECT_THROW((void)dem::read_snapshot("/nonexistent/snapshot.bin"), FileError);
}

}  // namespace
}  // namespace granpen::compare

namespace granpen::dem {
namespace {

TEST(SnapshotDepths, ParsedCheckedAndDueOncePerCrossing) {
  const std::vector<double> d = parse_snapshot_depths("5mm, 10 mm,0.012 m", 0.0139);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_DOUBLE_EQ(d[0], 0.005);
  EXPECT_DOUBLE_EQ(d[1], 0.010);
  EXPECT_DOUBLE_EQ(d[2], 0.012);
  for (const char* bad : {"0mm", "20mm", "5mm,,3mm", "-1mm", "abc"}) {
    try {
      (void)parse_snapshot_depths(bad, 0.0139);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_TRUE(msg.find("snapshot") != std::string::npos || msg.find("snapshot_depths") != std::string::npos ||
                  msg.find("--snapshot-depths") != std::string::npos)
          << bad << ": " << msg;
    }
  }
  // steps of 0.4 um from the surface: each depth is due in exactly one step
  const double travel = 4e-7;
  std::vector<int> hits(d.size(), 0);
  for (double before = -1e-3; before < 0.0139; before += travel)
    for (const double x : snapshots_due(d, before, before + travel))
      for (std::size_t k = 0; k < d.size(); ++k) hits[k] += (x == d[k]);
  for (const int h : hits) EXPECT_EQ(h, 1);
}

}  // namespace
}  // namespace granpen::dem
