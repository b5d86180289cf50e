// The pre-embedded rigid cone of the finite-element cross-check (fem/fem_punch with
// mesh.cone_half_angle > 0): the cut-out mesh, the Coulomb wall law on the face, the limit
// pressure against granpen's slip-line cone, and the stagnant zone under a blunt rough cone.
// Coarse meshes (a few seconds each); the full table is bench/fem_validation.sh.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "fem/fem_mesh.hpp"
#include "fem/fem_punch.hpp"
#include "slipline/slipline.hpp"

namespace granpen::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(FemConeMesh, CutsTheConeOutAndTagsItsFace) {
  const double theta = 30.0 * kDeg, a = 1.0, h = a / std::tan(theta);
  mesh::FemMeshSpec s{a, 4.0, 4.0 + h, 0.1, 0.8, 0.3, theta};
  const mesh::FemMesh m = mesh::build_fem_mesh(s);
  // The r-z area is the rectangle less the cone's triangular section.
  EXPECT_NEAR(mesh::total_area(m), 4.0 * (4.0 + h) - 0.5 * a * h, 1e-9);
  std::size_t face = 0, tip = 0;
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    if ((m.tags[i] & mesh::kTagIntruder) == 0U) continue;
    ++face;
    EXPECT_NEAR(m.nodes[i].y, -(a - m.nodes[i].x) * h / a, 1e-9);
    if ((m.tags[i] & mesh::kTagAxis) != 0U) {
      ++tip;
      EXPECT_NEAR(m.nodes[i].y, -h, 1e-12);
    }
  }
  // Face length 2a at h_edge = 0.1 a: at least 20 edges, 41 nodes with the mid-side ones.
  EXPECT_GE(face, 41U);
  EXPECT_EQ(tip, 1U);
  EXPECT_DOUBLE_EQ(mesh::cone_tip_depth(s), h);
}

TEST(FemConeMesh, RejectsBadCones) {
  mesh::FemMeshSpec s{1.0, 4.0, 4.0, 0.1, 0.8, 0.3, 3.0 * kDeg};
  EXPECT_THROW(mesh::build_fem_mesh(s), InputError);  // Theta below 5 deg
  s.cone_half_angle = 15.0 * kDeg;                    // tip at 3.73 m: too close to the bottom
  EXPECT_THROW(mesh::build_fem_mesh(s), InputError);
}

// phi = 30 deg, c = 0, weightless, surcharge P: K_phi = q_avg / P.
PunchProblem cone(double theta_deg, double mu, bool rough, double h_edge) {
  PunchProblem p;
  p.symmetry = Symmetry::kAxisymmetric;
  p.material = {1.0e6, 0.3, 0.0, 30.0 * kDeg, 30.0 * kDeg};
  p.surcharge = 1.0e3;
  p.rough = rough;
  p.wall_friction = mu;
  const double theta = theta_deg * kDeg, tip = 1.0 / std::tan(theta);
  p.mesh = {1.0, 7.0, 4.0 + tip, h_edge, 1.0, 0.3, theta};
  p.displacement = 0.4;
  p.increments = 20;
  return p;
}

// The ANGULAR cone of the paper (Theta = 30 deg, mu_og = 0.30): the face carries T = mu N in
// full sliding up the face, the contact stays compressive, and K_phi lies within 6 % of the
// slip-line cone (1.8 % above it on the bench mesh h_edge = 0.05 a).
TEST(FemCone, FrictionalConeMatchesSlipLine) {
  slipline::Problem s;
  s.geometry = slipline::Geometry::kCone;
  s.half_angle = 30.0 * kDeg;
  s.wall_friction = 0.30;
  s.phi = 30.0 * kDeg;
  s.surcharge = 1.0e3;
  s.radius = 1.0;
  s.n = 60;
  const double reference = slipline::solve(s).average_pressure / 1.0e3;

  const PunchResult r = run_punch(cone(30.0, 0.30, false, 0.12), {});
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_TRUE(r.plateau);
  const double K = r.limit_pressure / 1.0e3;
  const ContactCheck& c = r.contact;
  std::printf("cone 30 deg, mu 0.3: K_phi FE %.3f, slip line %.3f; T/N %.4f, %zu face nodes, "
              "%zu reversed, %zu in tension, %zu elements, %d Newton, %.1f s\n",
              K, reference, c.tangential_force / c.normal_force, c.face_nodes,
              c.reverse_slip_nodes, c.tension_nodes, r.elements, r.newton_iterations, r.seconds);
  EXPECT_NEAR(K, reference, 0.06 * reference);
  // The wall law on every face node but the fixed tip: T / N = mu up to the tip's share.
  EXPECT_NEAR(c.tangential_force / c.normal_force, 0.30, 0.01);
  EXPECT_EQ(c.reverse_slip_nodes, 0U);
  EXPECT_EQ(c.tension_nodes, 0U);
  // The vertical force balances the face's normal and friction forces.
  const double theta = 30.0 * kDeg;
  EXPECT_NEAR(r.limit_force,
              c.normal_force * std::sin(theta) + c.tangential_force * std::cos(theta),
              1e-6 * r.limit_force);
}

// Smooth <= frictional <= rough: the wall friction raises the load.
TEST(FemCone, WallFrictionOrdersTheLimitLoads) {
  const double smooth = run_punch(cone(45.0, 0.0, false, 0.15), {}).limit_pressure;
  const double friction = run_punch(cone(45.0, 0.30, false, 0.15), {}).limit_pressure;
  const double rough = run_punch(cone(45.0, 0.0, true, 0.15), {}).limit_pressure;
  std::printf("cone 45 deg: K_phi smooth %.3f, mu 0.3 %.3f, rough %.3f\n", smooth / 1e3,
              friction / 1e3, rough / 1e3);
  EXPECT_LT(smooth, friction);
  EXPECT_LE(friction, rough * 1.001);
}

// A blunt rough cone (Theta = 75 deg > beta = 30 deg): a non-flowing cone of soil is pushed
// ahead of it, reaching below the tip on the axis (bench mesh: apex 0.45-0.5 a below the surface,
// tip at 0.27 a; the slip-line stagnant cone of half-angle beta would reach a cot(beta) = 1.73 a),
// and the limit load is within 5 % of the slip-line stagnant-zone value.
TEST(FemCone, BluntConePushesAStagnantZone) {
  slipline::Problem s;
  s.geometry = slipline::Geometry::kCone;
  s.half_angle = 75.0 * kDeg;
  s.wall_friction = 0.30;
  s.phi = 30.0 * kDeg;
  s.surcharge = 1.0e3;
  s.radius = 1.0;
  s.n = 60;
  const slipline::Solution sl = slipline::solve(s);
  ASSERT_TRUE(sl.stagnant_zone);
  const double reference = sl.average_pressure / 1.0e3;

  const PunchProblem p = cone(75.0, 0.0, true, 0.12);
  const PunchResult r = run_punch(p, {});
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  const StagnantZone z = stagnant_zone(p, r);
  const double K = r.limit_pressure / 1.0e3;
  std::printf("cone 75 deg rough: K_phi %.3f (slip line, stagnant cone: %.3f), rigid zone apex "
              "%.3f a (tip %.3f a), half-angle %.1f deg (beta 30)\n",
              K, reference, z.apex_depth, z.tip_depth, z.half_angle / kDeg);
  EXPECT_NEAR(K, reference, 0.05 * reference);
  EXPECT_GT(z.apex_depth, z.tip_depth + 0.15);
  EXPECT_LT(z.half_angle, 75.0 * kDeg);
  // Deeper on the axis the soil flows (the rigid zone ends).
  EXPECT_LT(z.apex_depth, 2.0);
}

TEST(FemCone, RejectsWallFrictionOnAFlatPunch) {
  PunchProblem p = cone(30.0, 0.3, false, 0.12);
  p.mesh.cone_half_angle = 0.0;
  EXPECT_THROW(run_punch(p, {}), InputError);
  p = cone(30.0, 1.5, false, 0.12);
  EXPECT_THROW(run_punch(p, {}), InputError);
}

}  // namespace
}  // namespace granpen::fem
