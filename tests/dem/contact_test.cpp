// Contact sub-models against closed forms: Hertz force and restitution, the Coulomb cap, the
// rolling and twisting caps of Eq. (5), the bond of Eq. (6), and the history bookkeeping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/bond.hpp"
#include "dem/contact_model.hpp"
#include "dem/hertz.hpp"
#include "dem/rolling.hpp"
#include "dem/system.hpp"
#include "dem/tangential.hpp"

namespace granpen::dem {
namespace {

constexpr double kE = 1.0e8, kNu = 0.25, kRho = 2500.0;
constexpr double kR = 1.0e-3;

double sphere_mass(double r) { return kRho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

ContactSpec spec(double e = 0.9, double mu = 0.3) {
  ContactSpec s;
  s.youngs_modulus = kE;
  s.poisson_ratio = kNu;
  s.restitution = e;
  s.friction_pp = s.friction_floor = s.friction_cone = mu;
  s.chi = 0.0;
  s.rolling = RollingModel::kNone;
  s.twisting = TwistingModel::kNone;
  return s;
}

SystemConfig config(double dt = 1e-7) {
  SystemConfig c;
  c.width_x = c.width_y = 0.05;
  c.gravity = 0.0;
  c.timestep = dt;
  c.skin = 0.2e-3;
  c.density = kRho;
  return c;
}

// Two equal spheres at height z (far from the floor) approaching head-on along x.
Particles head_on(double v, double gap) {
  Particles p;
  p.add(1, kR, sphere_mass(kR), {0.02 - kR - 0.5 * gap, 0.025, 0.02});
  p.add(2, kR, sphere_mass(kR), {0.02 + kR + 0.5 * gap, 0.025, 0.02});
  p.vx = {v, -v};
  return p;
}

TEST(Hertz, StaticForceMatchesClosedForm) {
  // At rest with overlap delta: F = 4/3 E* sqrt(r*) delta^(3/2) (Hertz 1882; Eq. 4 k_n delta).
  const double delta = 2.0e-6;
  Particles p = head_on(0.0, -delta);
  System sys(config(), ContactModel::from_spec(spec()), p);
  const double e_eff = kE / (2.0 * (1.0 - kNu * kNu));
  const double f = 4.0 / 3.0 * e_eff * std::sqrt(0.5 * kR) * std::pow(delta, 1.5);
  const auto& q = sys.particles();
  const std::size_t left = q.id[0] == 1 ? 0 : 1;
  EXPECT_NEAR(q.fx[left], -f, 1e-9 * f);
  EXPECT_NEAR(q.fx[1 - left], f, 1e-9 * f);
  // force vs overlap: exponent 3/2
  const HertzCoefficients c1 = hertz_coefficients(elastic_pair(kE, kNu), 0.0, 0.5 * kR, 1.0, 1e-6);
  const HertzCoefficients c2 = hertz_coefficients(elastic_pair(kE, kNu), 0.0, 0.5 * kR, 1.0, 4e-6);
  EXPECT_NEAR(hertz_normal_force(c2, 4e-6, 0.0) / hertz_normal_force(c1, 1e-6, 0.0), 8.0, 1e-12);
}

double measured_restitution(double e, double v) {
  Particles p = head_on(v, 1e-6);
  System sys(config(), ContactModel::from_spec(spec(e, 0.0)), p);
  for (int k = 0; k < 200000; ++k) {
    sys.step();
    const auto& q = sys.particles();
    const double gap = std::abs(q.x[1] - q.x[0]) - 2.0 * kR;
    if (gap > 2e-6 && (q.vx[0] - q.vx[1]) * (q.x[0] - q.x[1]) > 0.0) break;
  }
  const auto& q = sys.particles();
  return std::abs(q.vx[1] - q.vx[0]) / (2.0 * v);
}

TEST(Hertz, RestitutionOfHeadOnCollision) {
  // e = 0.90 within 1 % (Eq. 4 damping; LIGGGHTS measures 0.9004 for a bounce at 0.05 m/s).
  for (double v : {0.05, 0.5}) {
    const double e = measured_restitution(0.9, v);
    EXPECT_NEAR(e, 0.9, 0.009) << "v = " << v;
  }
  EXPECT_NEAR(measured_restitution(1.0, 0.1), 1.0, 1e-4);  // no damping: elastic
}

TEST(Tangential, CoulombCapAndSpring) {
  const Vec3 n{0, 0, 1};
  Vec3 s{};
  bool sliding = false;
  const double kt = 1e4, gt = 0.0, mu = 0.3, fn = 1.0, dt = 1e-6;
  // small displacement: elastic, F = -kt s
  Vec3 f = tangential_force(s, {1e-3, 0, 0}, n, kt, gt, mu, fn, dt, sliding);
  EXPECT_FALSE(sliding);
  EXPECT_NEAR(f.x, -kt * 1e-9, 1e-18);
  // keep sliding: force capped at mu Fn, spring rescaled to mu Fn / kt
  for (int k = 0; k < 100000; ++k) f = tangential_force(s, {1e-1, 0, 0}, n, kt, gt, mu, fn, dt, sliding);
  EXPECT_TRUE(sliding);
  EXPECT_NEAR(norm(f), mu * fn, 1e-12);
  EXPECT_NEAR(s.x, mu * fn / kt, 1e-15);
  // the normal component of the history is removed (contact plane rotation)
  Vec3 s2{1e-6, 0, 1e-6};
  (void)tangential_force(s2, {}, n, kt, gt, mu, fn, dt, sliding);
  EXPECT_EQ(s2.z, 0.0);
}

TEST(Rolling, JiangCapOfEq5) {
  const Vec3 n{0, 0, 1};
  const double chi = 0.3, r_eff = 1e-3, kn = 1e4, gn = 0.0, fn = 2.0, dt = 1e-6;
  Vec3 th{};
  bool lim = false;
  Vec3 m;
  // spring regime: M = -0.25 (chi r*)^2 kn theta
  m = jiang_rolling_torque(th, {1.0, 0, 0}, n, chi, r_eff, kn, gn, fn, dt, lim);
  EXPECT_FALSE(lim);
  EXPECT_NEAR(m.x, -0.25 * std::pow(chi * r_eff, 2) * kn * 1e-6, 1e-20);
  for (int k = 0; k < 1000000 && !lim; ++k)
    m = jiang_rolling_torque(th, {100.0, 0, 0}, n, chi, r_eff, kn, gn, fn, dt, lim);
  EXPECT_TRUE(lim);
  EXPECT_NEAR(norm(m), 0.525 * fn * chi * r_eff, 1e-15);
  m = jiang_rolling_torque(th, {100.0, 0, 0}, n, chi, r_eff, kn, gn, fn, dt, lim);
  EXPECT_TRUE(lim);
  EXPECT_NEAR(norm(m), 0.525 * fn * chi * r_eff, 1e-15);
}

TEST(Twisting, JiangCapOfEq5) {
  const double chi = 0.3, r_eff = 1e-3, kt = 1e4, gt = 0.0, mu = 0.7, fn = 2.0, dt = 1e-6;
  double th = 0.0;
  bool lim = false;
  double m = jiang_twisting_torque(th, 1.0, chi, r_eff, kt, gt, mu, fn, dt, lim);
  EXPECT_NEAR(m, -0.5 * std::pow(chi * r_eff, 2) * kt * 1e-6, 1e-20);
  for (int k = 0; k < 1000000 && !lim; ++k)
    m = jiang_twisting_torque(th, 1.0, chi, r_eff, kt, gt, mu, fn, dt, lim);
  EXPECT_TRUE(lim);
  EXPECT_NEAR(std::abs(m), 0.65 * mu * fn * chi * r_eff, 1e-15);
}

TEST(Rolling, Epsd3Cap) {
  const Vec3 n{0, 0, 1};
  Epsd3Params p{0.021, 1.0, 0.0};
  Vec3 ms{};
  bool lim = false;
  Vec3 m;
  for (int k = 0; k < 1000000 && !lim; ++k)
    m = epsd3_rolling_torque(ms, {0, 1.0e4, 0}, n, p, 1e-3, 1e4, 1e-9, 2.0, 1e-6, lim);
  EXPECT_TRUE(lim);
  EXPECT_NEAR(norm(m), 0.021 * 1e-3 * 2.0, 1e-15);
  EXPECT_GT(m.y * -1.0, 0.0);  // opposes the rolling
}

TEST(Bond, Eq6InContactSeparationAndApproach) {
  const BondParams p{49.0 / 0.7, 0.1};
  const double rsum = 2.0e-3;
  const double f0 = 49.0 / 0.7 * rsum * rsum;
  double bonded = 0.0;
  // approach before any contact: zero
  EXPECT_EQ(bond_force(p, rsum, 1e-5, -0.01, bonded), 0.0);
  // in contact
  EXPECT_DOUBLE_EQ(bond_force(p, rsum, -1e-6, 0.0, bonded), f0);
  EXPECT_EQ(bonded, 1.0);
  // separating at half the reach: half the force
  EXPECT_NEAR(bond_force(p, rsum, 0.5 * 0.1 * rsum, 0.01, bonded), 0.5 * f0, 1e-12 * f0);
  // approaching while bonded: zero, bond kept
  EXPECT_EQ(bond_force(p, rsum, 0.5 * 0.1 * rsum, -0.01, bonded), 0.0);
  EXPECT_EQ(bonded, 1.0);
  // beyond the reach: zero and broken, and stays zero when separating again
  EXPECT_EQ(bond_force(p, rsum, 1.01 * 0.1 * rsum, 0.01, bonded), 0.0);
  EXPECT_EQ(bonded, 0.0);
  EXPECT_EQ(bond_force(p, rsum, 0.5 * 0.1 * rsum, 0.01, bonded), 0.0);
}

TEST(Bond, PairPullsBackInSystem) {
  ContactSpec s = spec(0.9, 0.5);
  s.cohesion = 49.0;
  Particles p = head_on(0.0, -1e-7);  // just touching
  System sys(config(), ContactModel::from_spec(s), p);
  // pull apart slowly: while the bridge holds, the pair is attracted
  auto& q = sys.particles_mut();
  q.vx[0] = q.id[0] == 1 ? -0.05 : 0.05;
  q.vx[1] = -q.vx[0];
  for (int k = 0; k < 300; ++k) sys.step();
  const std::size_t left = sys.particles().id[0] == 1 ? 0 : 1;
  const double gap = std::abs(sys.particles().x[1] - sys.particles().x[0]) - 2 * kR;
  ASSERT_GT(gap, 0.0);
  ASSERT_LT(gap, 0.1 * 2 * kR);
  EXPECT_GT(sys.particles().fx[left], 0.0);  // pulled towards the right partner
  const double f0 = 49.0 / 0.5 * 4 * kR * kR;
  EXPECT_NEAR(sys.particles().fx[left], f0 * (1.0 - gap / (0.2 * kR)), 1e-6 * f0);
}

TEST(ContactModel, HistoryLayoutAndCitations) {
  ContactSpec s = spec();
  s.rolling = RollingModel::kJiang;
  s.twisting = TwistingModel::kJiang;
  s.cohesion = 10.0;
  const ContactModel m = ContactModel::from_spec(s);
  EXPECT_EQ(m.stride, 3 + 3 + 1 + 1);
  EXPECT_EQ(m.wall_stride, 7);
  EXPECT_EQ(m.off_bond, 7);
  const auto keys = m.citations();
  EXPECT_NE(std::find(keys.begin(), keys.end(), "jiang2015"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "tsuji1992"), keys.end());
  s.friction_pp = 0.0;
  EXPECT_THROW(ContactModel::from_spec(s), InputError);
}

}  // namespace
}  // namespace granpen::dem
