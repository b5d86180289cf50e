// Mohr-Coulomb return map (fem/fem_mohr_coulomb) against closed-form states: elastic, the
// main plane (associated and psi = 0), both edges, the apex, Tresca's pure shear and edges; the
// consistent tangent against the closed form of the plane return; in-plane rotation invariance.
#include "fem/fem_mohr_coulomb.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace granpen::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kE = 1.0e7, kNu = 0.3;

Vec4 stress(double rr, double zz, double tt, double rz) {
  Vec4 s;
  s << rr, zz, tt, rz;
  return s;
}

double lame_lambda() { return kE * kNu / ((1.0 + kNu) * (1.0 - 2.0 * kNu)); }
double shear_modulus() { return kE / (2.0 * (1.0 + kNu)); }

TEST(FemMohrCoulomb, ElasticTrialIsKept) {
  const MohrCoulomb m{kE, kNu, 1e3, 30.0 * kDeg, 30.0 * kDeg};
  const Vec4 t = stress(-1e3, -2e3, -1.5e3, 100.0);
  const ReturnResult r = return_map(m, t);
  EXPECT_EQ(r.region, ReturnRegion::kElastic);
  EXPECT_EQ((r.stress - t).norm(), 0.0);
}

TEST(FemMohrCoulomb, TrescaPureShearReturnsToTheCohesion) {
  constexpr double kC = 1e3;
  const MohrCoulomb m{kE, kNu, kC, 0.0, 0.0};
  const ReturnResult r = return_map(m, stress(0.0, 0.0, 0.0, 2.0 * kC));
  EXPECT_EQ(r.region, ReturnRegion::kPlane);
  EXPECT_NEAR((r.stress - stress(0.0, 0.0, 0.0, kC)).norm(), 0.0, 1e-9 * kC);
}

TEST(FemMohrCoulomb, TrescaEdgesKeepTheMeanStress) {
  constexpr double kC = 1e3;
  const MohrCoulomb m{kE, kNu, kC, 0.0, 0.0};
  // Upper edge: (s1, s2, s3) = (0, -0.1, -4) c -> s1 = s2 = p + 2c/3, s3 = p - 4c/3.
  {
    const ReturnResult r = return_map(m, stress(0.0, -4.0 * kC, -0.1 * kC, 0.0));
    const double p = -4.1 * kC / 3.0;
    EXPECT_EQ(r.region, ReturnRegion::kEdgeUpper);
    EXPECT_NEAR(r.stress(0), p + 2.0 * kC / 3.0, 1e-9 * kC);
    EXPECT_NEAR(r.stress(2), p + 2.0 * kC / 3.0, 1e-9 * kC);
    EXPECT_NEAR(r.stress(1), p - 4.0 * kC / 3.0, 1e-9 * kC);
  }
  // Lower edge: (0, -3.9, -4) c -> s1 = p + 4c/3, s2 = s3 = p - 2c/3.
  {
    const ReturnResult r = return_map(m, stress(0.0, -4.0 * kC, -3.9 * kC, 0.0));
    const double p = -7.9 * kC / 3.0;
    EXPECT_EQ(r.region, ReturnRegion::kEdgeLower);
    EXPECT_NEAR(r.stress(0), p + 4.0 * kC / 3.0, 1e-9 * kC);
    EXPECT_NEAR(r.stress(1), p - 2.0 * kC / 3.0, 1e-9 * kC);
    EXPECT_NEAR(r.stress(2), p - 2.0 * kC / 3.0, 1e-9 * kC);
  }
}

TEST(FemMohrCoulomb, AssociatedPlaneReturnIsTheClosedForm) {
  const double phi = 30.0 * kDeg, s = std::sin(phi), c = 500.0;
  const MohrCoulomb m{kE, kNu, c, phi, phi};
  // Principal order: s1 = rr, s2 = tt, s3 = zz.
  const Vec4 t = stress(-1e3, -10e3, -4e3, 0.0);
  const ReturnResult r = return_map(m, t);
  ASSERT_EQ(r.region, ReturnRegion::kPlane);
  // de Souza Neto et al. (2008) Box 8.5: s = s_trial - dl D n, dl = f / (n . D n).
  const double n1 = 1.0 + s, n3 = -(1.0 - s);
  const double lam = lame_lambda(), mu = shear_modulus();
  const double f = n1 * t(0) + n3 * t(1) - 2.0 * c * std::cos(phi);
  const double nDn = lam * (n1 + n3) * (n1 + n3) + 2.0 * mu * (n1 * n1 + n3 * n3);
  const double dl = f / nDn;
  EXPECT_NEAR(r.stress(0), t(0) - dl * (lam * (n1 + n3) + 2.0 * mu * n1), 1e-6);
  EXPECT_NEAR(r.stress(2), t(2) - dl * lam * (n1 + n3), 1e-6);
  EXPECT_NEAR(r.stress(1), t(1) - dl * (lam * (n1 + n3) + 2.0 * mu * n3), 1e-6);
  EXPECT_NEAR(yield_function(m, r.stress), 0.0, 1e-8);
}

TEST(FemMohrCoulomb, NonAssociatedZeroDilationKeepsTheMean) {
  const MohrCoulomb m{kE, kNu, 0.0, 35.0 * kDeg, 0.0};
  const Vec4 t = stress(-1e3, -10e3, -4e3, 2e3);
  const ReturnResult r = return_map(m, t);
  EXPECT_NE(r.region, ReturnRegion::kElastic);
  EXPECT_NEAR(r.stress.head<3>().sum(), t.head<3>().sum(), 1e-8);
  EXPECT_NEAR(yield_function(m, r.stress), 0.0, 1e-8);
}

TEST(FemMohrCoulomb, CompressionEdgeIsSymmetricWithEqualMultipliers) {
  const double phi = 30.0 * kDeg, s = std::sin(phi);
  const MohrCoulomb m{kE, kNu, 0.0, phi, phi};
  // Triaxial state: s1 = zz, s2 = s3 = rr = tt.
  const Vec4 t = stress(-10e3, -1e3, -10e3, 0.0);
  const ReturnResult r = return_map(m, t);
  ASSERT_EQ(r.region, ReturnRegion::kEdgeLower);
  EXPECT_NEAR(r.stress(0), r.stress(2), 1e-9);
  EXPECT_NEAR(yield_function(m, r.stress), 0.0, 1e-8);
  // Plastic strain D^-1 (t - s) along n_a + n_c = (2(1+s), -(1-s), -(1-s)) in (s1, s2, s3).
  const Vec4 ep = elastic_matrix(kE, kNu).ldlt().solve(t - r.stress);
  EXPECT_NEAR(ep(0) / ep(1), -(1.0 - s) / (2.0 * (1.0 + s)), 1e-6);
  EXPECT_NEAR(ep(2) / ep(1), -(1.0 - s) / (2.0 * (1.0 + s)), 1e-6);
}

TEST(FemMohrCoulomb, ExtensionEdge) {
  const MohrCoulomb m{kE, kNu, 0.0, 30.0 * kDeg, 30.0 * kDeg};
  // s1 = s2 = rr = tt > s3 = zz.
  const ReturnResult r = return_map(m, stress(-1e3, -10e3, -1e3, 0.0));
  ASSERT_EQ(r.region, ReturnRegion::kEdgeUpper);
  EXPECT_NEAR(r.stress(0), r.stress(2), 1e-9);
  EXPECT_NEAR(yield_function(m, r.stress), 0.0, 1e-8);
}

TEST(FemMohrCoulomb, TensileTrialsReturnToTheApex) {
  const double phi = 30.0 * kDeg, c = 10.0;
  const MohrCoulomb m{kE, kNu, c, phi, phi};
  const double apex = c / std::tan(phi);
  for (const Vec4& t : {stress(30.0, 30.0, 30.0, 0.0), stress(100.0, 80.0, 90.0, 5.0)}) {
    const ReturnResult r = return_map(m, t);
    EXPECT_EQ(r.region, ReturnRegion::kApex);
    EXPECT_NEAR((r.stress - stress(apex, apex, apex, 0.0)).norm(), 0.0, 1e-9);
  }
}

TEST(FemMohrCoulomb, TangentOfThePlaneReturnIsTheClosedForm) {
  const double phi = 30.0 * kDeg, psi = 10.0 * kDeg, c = 500.0;
  const MohrCoulomb m{kE, kNu, c, phi, psi};
  const Vec4 t = stress(-1e3, -10e3, -4e3, 0.0);
  ASSERT_EQ(return_map(m, t).region, ReturnRegion::kPlane);
  // d s / d s_trial = I - D g n^T / (n . D g) in principal space (directions fixed here).
  const double lam = lame_lambda(), mu = shear_modulus();
  Eigen::Matrix3d D = lam * Eigen::Matrix3d::Ones() + 2.0 * mu * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d n(1.0 + std::sin(phi), 0.0, -(1.0 - std::sin(phi)));
  const Eigen::Vector3d g(1.0 + std::sin(psi), 0.0, -(1.0 - std::sin(psi)));
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - (D * g) * n.transpose() / n.dot(D * g);
  const Mat4 J = return_map_derivative(m, t);
  const int slot[3] = {0, 2, 1};  // principal i -> vector component
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(J(slot[i], slot[j]), P(i, j), 1e-6) << i << j;
}

// The closed-form derivative (projection + rotation of the principal directions) against
// central differences of the return map, over random trials that reach every region.
TEST(FemMohrCoulomb, ClosedFormTangentMatchesNumericalDerivative) {
  std::size_t seed = 12345;
  auto uniform = [&seed]() {  // a small LCG: the test must not depend on the library's RNG
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  int regions[5] = {0, 0, 0, 0, 0};
  for (const MohrCoulomb& m : {MohrCoulomb{kE, kNu, 1e3, 0.0, 0.0},
                               MohrCoulomb{kE, kNu, 500.0, 30.0 * kDeg, 30.0 * kDeg},
                               MohrCoulomb{kE, kNu, 100.0, 30.0 * kDeg, 0.0}})
    for (int k = 0; k < 200; ++k) {
      const Vec4 t = stress(1e4 * (uniform() - 0.7), 1e4 * (uniform() - 0.7),
                            1e4 * (uniform() - 0.7), 4e3 * (uniform() - 0.5));
      const ReturnResult r = return_map(m, t);
      ++regions[static_cast<int>(r.region)];
      const Mat4 A = return_map_derivative(m, t), F = return_map_derivative_numerical(m, t);
      EXPECT_LT((A - F).norm(), 1e-6 * std::max(F.norm(), 1.0)) << region_name(r.region);
    }
  for (int i = 0; i < 5; ++i) EXPECT_GT(regions[i], 0) << region_name(static_cast<ReturnRegion>(i));
}

TEST(FemMohrCoulomb, InPlaneRotationCommutesWithTheReturn) {
  const MohrCoulomb m{kE, kNu, 200.0, 25.0 * kDeg, 25.0 * kDeg};
  const Vec4 t = stress(-1e3, -10e3, -4e3, 0.0);
  const ReturnResult r0 = return_map(m, t);
  const double a = 0.4;
  auto rotate = [a](const Vec4& s) {
    const double c = std::cos(a), sn = std::sin(a);
    return stress(c * c * s(0) + sn * sn * s(1) - 2 * sn * c * s(3),
                  sn * sn * s(0) + c * c * s(1) + 2 * sn * c * s(3), s(2),
                  sn * c * (s(0) - s(1)) + (c * c - sn * sn) * s(3));
  };
  const ReturnResult r1 = return_map(m, rotate(t));
  EXPECT_NEAR((r1.stress - rotate(r0.stress)).norm(), 0.0, 1e-8);
}

TEST(FemMohrCoulomb, ValidationNamesTheParameter) {
  try {
    validate(MohrCoulomb{kE, kNu, 0.0, 65.0 * kDeg, 0.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("friction angle phi = 65"), std::string::npos);
  }
  EXPECT_THROW(validate(MohrCoulomb{kE, kNu, 1.0, 20.0 * kDeg, 25.0 * kDeg}), InputError);
  EXPECT_THROW(validate(MohrCoulomb{kE, 0.5, 1.0, 20.0 * kDeg, 0.0}), InputError);
  EXPECT_THROW(validate(MohrCoulomb{kE, kNu, 0.0, 0.0, 0.0}), InputError);
}

}  // namespace
}  // namespace granpen::fem
