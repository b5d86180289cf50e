// The contact-recording API of System (set_record_contacts / contacts()): recorded forces
// against closed forms (Hertz pair, a grain resting on the floor), Newton-3 consistency of the
// records of a settled bed, identical dynamics with recording on and off, and off by default.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "dem/contact_model.hpp"
#include "dem/system.hpp"
#include "dem/workflow.hpp"

namespace granpen::dem {
namespace {

constexpr double kE = 1.0e8, kNu = 0.25, kRho = 2500.0;
constexpr double kR = 1.0e-3;

double sphere_mass(double r) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

ContactSpec spec(double mu = 0.3) {
  ContactSpec s;
  s.youngs_modulus = kE;
  s.poisson_ratio = kNu;
  s.restitution = 0.5;
  s.friction_pp = s.friction_floor = s.friction_cone = mu;
  s.rolling = RollingModel::kNone;
  s.twisting = TwistingModel::kNone;
  return s;
}

SystemConfig config(double g, double dt = 1e-7) {
  SystemConfig c;
  c.width_x = c.width_y = 0.05;
  c.gravity = g;
  c.timestep = dt;
  c.skin = 0.2e-3;
  c.density = kRho;
  return c;
}

TEST(ContactRecords, OffByDefaultAndHertzPairWhenOn) {
  const double delta = 2.0e-6;
  Particles p;
  // pair across the periodic x boundary: i near x = 0, j near x = L
  p.add(1, kR, sphere_mass(kR), {kR - 0.5 * delta - 0.0001e-3, 0.025, 0.02});
  p.add(2, kR, sphere_mass(kR), {0.05 - kR + 0.5 * delta - 0.0001e-3, 0.025, 0.02});
  System sys(config(0.0), ContactModel::from_spec(spec()), p);
  EXPECT_TRUE(sys.contacts().empty()) << "recording is off by default";
  sys.set_record_contacts(true);
  sys.compute_forces();
  ASSERT_EQ(sys.contacts().size(), 1u);
  const ContactRecord& c = sys.contacts()[0];
  const Particles& q = sys.particles();
  const double e_eff = kE / (2.0 * (1.0 - kNu * kNu));
  const double f = 4.0 / 3.0 * e_eff * std::sqrt(0.5 * kR) * std::pow(delta, 1.5);
  // Hertz along the line of centres; i is the lower index, the force pushes it away from j
  EXPECT_NEAR(std::abs(c.force_on_i.x), f, 1e-9 * f);
  EXPECT_NEAR(c.force_on_i.y, 0.0, 1e-12 * f);
  EXPECT_NEAR(c.force_on_i.z, 0.0, 1e-12 * f);
  EXPECT_DOUBLE_EQ(c.force_on_i.x, q.fx[c.i]);
  EXPECT_DOUBLE_EQ(-c.force_on_i.x, q.fx[c.j]);
  // the point lies between the centres, on i's side of the boundary: |point - x_i| = r - delta/2
  const double dxp = c.point.x - q.x[c.i];
  EXPECT_NEAR(std::abs(dxp), kR - 0.5 * delta, 1e-12);
  EXPECT_LT(std::abs(dxp), 2.0 * kR) << "point not on i's side of the periodic boundary";
  EXPECT_LT(dxp * c.force_on_i.x, 0.0) << "the point is on the side of j (the force pushes i away)";
  // off again: no new records, the old ones are kept
  sys.set_record_contacts(false);
  sys.particles_mut().x[0] += 0.001;  // out of contact
  sys.compute_forces();
  EXPECT_EQ(sys.contacts().size(), 1u);
  sys.set_record_contacts(true);
  sys.compute_forces();
  EXPECT_TRUE(sys.contacts().empty());
}

TEST(ContactRecords, GrainRestingOnFloorCarriesItsWeight) {
  Particles p;
  p.add(7, kR, sphere_mass(kR), {0.01, 0.01, kR * 0.999});
  System sys(config(9.81, 2e-7), ContactModel::from_spec(spec()), p);
  for (int k = 0; k < 60000; ++k) sys.step();  // settles (e = 0.5)
  sys.set_record_contacts(true);
  sys.step();
  ASSERT_EQ(sys.contacts().size(), 1u);
  const ContactRecord& c = sys.contacts()[0];
  EXPECT_EQ(c.j, ContactRecord::kFloor);
  EXPECT_EQ(c.i, 0u);
  const double w = sphere_mass(kR) * 9.81;
  EXPECT_NEAR(c.force_on_i.z, w, 1e-4 * w);
  EXPECT_NEAR(c.point.z, 0.0, 1e-15);
  EXPECT_NEAR(c.point.x, sys.particles().x[0], 1e-15);
}

TEST(ContactRecords, BedNewtonThreeAndSameDynamics) {
  // A two-layer bed of the small case's grains (Jiang rolling + twisting) built in contact (a
  // 6 x 6 square layer on the floor, 5 x 5 grains in its hollows), a cone pressed into the
  // middle top grain: the records of one step sum to the particle forces, pair records appear once
  // per pair (i < j), the cone records sum to minus the cone force, and recording does not
  // change the dynamics (200 more steps).
  DemCase c = load_case(std::string(GRANPEN_SOURCE_DIR) + "/cases/dem/small.toml");
  c.run.checkpoint_interval = 0.0;
  const double rg = 0.5 * c.particles.diameters[0], ov = 1e-6;
  const double mg = c.particles.density * 4.0 / 3.0 * std::numbers::pi * rg * rg * rg;
  const double sp = 2.0 * rg - ov, x0 = 5e-3;
  const double z2 = rg - ov + std::sqrt(sp * sp - 0.5 * sp * sp);
  Particles p;
  std::int64_t id = 1;
  for (int ix = 0; ix < 6; ++ix)
    for (int iy = 0; iy < 6; ++iy) p.add(id++, rg, mg, {x0 + ix * sp, x0 + iy * sp, rg - ov});
  for (int ix = 0; ix < 5; ++ix)
    for (int iy = 0; iy < 5; ++iy)
      p.add(id++, rg, mg, {x0 + (ix + 0.5) * sp, x0 + (iy + 0.5) * sp, z2});
  for (const int threads : {1, 2}) {
    System a(system_config(c, threads), material_model(c), p);
    System b(system_config(c, threads), material_model(c), p);
    b.set_record_contacts(true);
    ConeState cone;
    cone.geometry = ConeGeometry{c.cone.half_angle, c.cone.radius, c.cone.shaft_length};
    cone.tip = {x0 + 2.5 * sp, x0 + 2.5 * sp, z2 + rg - 2e-6};
    cone.velocity = {0.0, 0.0, -0.05};
    a.set_cone(cone);
    b.set_cone(cone);
    a.step();
    b.step();  // the records of this step are checked (the bed is still in contact)
    const Particles& pb = b.particles();
    const std::vector<ContactRecord>& rec = b.contacts();
    std::size_t floor = 0, cone_n = 0;
    std::vector<Vec3> sum(pb.size());
    Vec3 cone_sum;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> seen;
    for (const ContactRecord& r : rec) {
      ASSERT_LT(r.i, pb.size());
      sum[r.i] += r.force_on_i;
      if (r.j == ContactRecord::kFloor) { ++floor; continue; }
      if (r.j == ContactRecord::kCone) { ++cone_n; cone_sum += r.force_on_i; continue; }
      ASSERT_LT(r.j, pb.size());
      EXPECT_LT(r.i, r.j);
      EXPECT_EQ(++seen[std::make_pair(r.i, r.j)], 1) << "pair recorded twice";
      sum[r.j] -= r.force_on_i;  // Newton 3
      const double dx = r.point.x - pb.x[r.i], dy = r.point.y - pb.y[r.i], dz = r.point.z - pb.z[r.i];
      EXPECT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), pb.radius[r.i] * 1.0000001);
    }
    EXPECT_GE(floor, 30u);
    EXPECT_GT(cone_n, 0u) << "the cone touches no grain";
    EXPECT_GE(seen.size(), 80u);
    double fmax = 0.0;
    for (std::size_t i = 0; i < pb.size(); ++i) fmax = std::max(fmax, std::abs(pb.fz[i]));
    for (std::size_t i = 0; i < pb.size(); ++i) {
      // the recorded contact forces plus gravity are the particle's force
      const double g = pb.mass[i] * c.run.gravity;
      EXPECT_NEAR(sum[i].x, pb.fx[i], 1e-9 * fmax) << i;
      EXPECT_NEAR(sum[i].y, pb.fy[i], 1e-9 * fmax) << i;
      EXPECT_NEAR(sum[i].z - g, pb.fz[i], 1e-9 * fmax) << i;
    }
    const Vec3 fc = b.cone()->force;
    EXPECT_NEAR(cone_sum.x, -fc.x, 1e-9 * fmax);
    EXPECT_NEAR(cone_sum.y, -fc.y, 1e-9 * fmax);
    EXPECT_NEAR(cone_sum.z, -fc.z, 1e-9 * fmax);
    for (int k = 0; k < 200; ++k) { a.step(); b.step(); }
    const Particles& pa = a.particles();
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t i = 0; i < pa.size(); ++i) {
      ASSERT_EQ(pa.id[i], pb.id[i]);
      ASSERT_EQ(pa.x[i], pb.x[i]) << "recording changed the dynamics, threads " << threads;
      ASSERT_EQ(pa.fz[i], pb.fz[i]);
    }
  }
}

}  // namespace
}  // namespace granpen::dem
