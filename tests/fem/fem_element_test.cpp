// The 6-node triangle (fem/fem_element): shape functions, Gauss rules, patch tests in plane
// strain and axial symmetry, and the observed order of an elastic solution under refinement.
#include "fem/fem_element.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include <Eigen/Sparse>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "fem/fem_assembly.hpp"

namespace granpen::fem {
namespace {

using Field = std::function<std::array<double, 2>(double r, double z)>;

TEST(FemElement, ShapeFunctionsPartitionUnityAndInterpolate) {
  for (const GaussPoint& gp : triangle_rule(6)) {
    const ShapeValues s = p2_shape(gp.xi, gp.eta);
    double sum = 0.0, dsum = 0.0;
    for (int i = 0; i < 6; ++i) {
      sum += s.N[i];
      dsum += s.dN_dxi[i] + s.dN_deta[i];
    }
    EXPECT_NEAR(sum, 1.0, 1e-14);
    EXPECT_NEAR(dsum, 0.0, 1e-13);
  }
  // Kronecker property at the nodes.
  const double nodes[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  for (int j = 0; j < 6; ++j) {
    const ShapeValues s = p2_shape(nodes[j][0], nodes[j][1]);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(s.N[i], i == j ? 1.0 : 0.0, 1e-14);
  }
}

TEST(FemElement, GaussRulesIntegrateTheirDegreeExactly) {
  // Integral of xi^p eta^q over the reference triangle: p! q! / (p + q + 2)!.
  auto exact = [](int p, int q) {
    return std::tgamma(p + 1.0) * std::tgamma(q + 1.0) / std::tgamma(p + q + 3.0);
  };
  for (auto [points, degree] : {std::pair{3, 2}, std::pair{6, 4}})
    for (int p = 0; p <= degree; ++p)
      for (int q = 0; p + q <= degree; ++q) {
        double sum = 0.0;
        for (const GaussPoint& gp : triangle_rule(points))
          sum += gp.weight * std::pow(gp.xi, p) * std::pow(gp.eta, q);
        EXPECT_NEAR(sum, exact(p, q), 1e-13) << points << " points, xi^" << p << " eta^" << q;
      }
  EXPECT_THROW(triangle_rule(4), InputError);
}

// Linear elastic solve on a mesh with the displacement prescribed on the whole boundary; returns
// the L2 error of the displacement against `exact`.
double elastic_error(const mesh::FemMesh& m, Symmetry symmetry, const Field& exact,
                     double* max_stress_error = nullptr, const Vec4* exact_stress = nullptr) {
  const double E = 1.0, nu = 0.3;
  const Mat4 D = elastic_matrix(E, nu);
  const std::size_t N = 2 * m.nodes.size();
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
  std::vector<char> fixed(N, 0);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.tags[i] != 0U) {
      const auto u = exact(m.nodes[i].x, m.nodes[i].y);
      fixed[2 * i] = fixed[2 * i + 1] = 1;
      g(static_cast<Eigen::Index>(2 * i)) = u[0];
      g(static_cast<Eigen::Index>(2 * i + 1)) = u[1];
    }
  const auto rule = triangle_rule(6);
  for (const mesh::Tri6& e : m.elements) {
    std::array<mesh::Point, 6> x;
    for (std::size_t i = 0; i < 6; ++i) x[i] = m.nodes[e[i]];
    Mat12 K = Mat12::Zero();
    for (const GaussPoint& gp : rule) {
      const PointGeometry pg = point_geometry(x, gp, symmetry);
      K += pg.B.transpose() * D * pg.B * pg.dV;
    }
    for (std::size_t i = 0; i < 12; ++i) {
      const std::size_t gi = 2 * e[i / 2] + i % 2;
      if (fixed[gi]) continue;
      for (std::size_t j = 0; j < 12; ++j) {
        const std::size_t gj = 2 * e[j / 2] + j % 2;
        const double k = K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
        if (fixed[gj])
          rhs(static_cast<Eigen::Index>(gi)) -= k * g(static_cast<Eigen::Index>(gj));
        else
          trip.emplace_back(static_cast<int>(gi), static_cast<int>(gj), k);
      }
    }
  }
  for (std::size_t i = 0; i < N; ++i)
    if (fixed[i]) {
      trip.emplace_back(static_cast<int>(i), static_cast<int>(i), 1.0);
      rhs(static_cast<Eigen::Index>(i)) = g(static_cast<Eigen::Index>(i));
    }
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  const Eigen::VectorXd u = lu.solve(rhs);
  double err2 = 0.0, stress_err = 0.0;
  for (const mesh::Tri6& e : m.elements) {
    std::array<mesh::Point, 6> x;
    Vec12 ue;
    for (std::size_t i = 0; i < 6; ++i) {
      x[i] = m.nodes[e[i]];
      ue(static_cast<Eigen::Index>(2 * i)) = u(static_cast<Eigen::Index>(2 * e[i]));
      ue(static_cast<Eigen::Index>(2 * i + 1)) = u(static_cast<Eigen::Index>(2 * e[i] + 1));
    }
    for (const GaussPoint& gp : rule) {
      const PointGeometry pg = point_geometry(x, gp, symmetry);
      double ur = 0.0, uz = 0.0;
      for (std::size_t i = 0; i < 6; ++i) {
        ur += pg.N[i] * ue(static_cast<Eigen::Index>(2 * i));
        uz += pg.N[i] * ue(static_cast<Eigen::Index>(2 * i + 1));
      }
      const auto ex = exact(pg.r, pg.z);
      err2 += ((ur - ex[0]) * (ur - ex[0]) + (uz - ex[1]) * (uz - ex[1])) * pg.dV;
      if (exact_stress != nullptr)
        stress_err = std::max(stress_err, (D * (pg.B * ue) - *exact_stress).cwiseAbs().maxCoeff());
    }
  }
  if (max_stress_error != nullptr) *max_stress_error = stress_err;
  return std::sqrt(err2);
}

mesh::FemMesh uniform_mesh(double h) { return mesh::build_fem_mesh({0.5, 1.0, 1.0, h, h, 0.0}); }

TEST(FemElement, PatchTestPlaneStrain) {
  // u linear: constant strain, reproduced exactly (interior nodes and stresses).
  const Field u = [](double r, double z) {
    return std::array<double, 2>{1e-3 * (1.0 + 2.0 * r - 0.5 * z), 1e-3 * (0.3 * r + 1.5 * z)};
  };
  Vec4 strain;
  strain << 2e-3, 1.5e-3, 0.0, (-0.5 + 0.3) * 1e-3;
  const Vec4 stress = elastic_matrix(1.0, 0.3) * strain;
  double stress_error = 1.0;
  EXPECT_LT(elastic_error(uniform_mesh(0.2), Symmetry::kPlaneStrain, u, &stress_error, &stress),
            1e-13);
  EXPECT_LT(stress_error, 1e-13);
}

TEST(FemElement, PatchTestAxisymmetric) {
  // u_r = a r, u_z = b z + c: constant strain (e_rr = e_tt = a), exact in axial symmetry.
  const Field u = [](double r, double z) {
    return std::array<double, 2>{2e-3 * r, -1e-3 * z + 4e-4};
  };
  Vec4 strain;
  strain << 2e-3, -1e-3, 2e-3, 0.0;
  const Vec4 stress = elastic_matrix(1.0, 0.3) * strain;
  double stress_error = 1.0;
  EXPECT_LT(elastic_error(uniform_mesh(0.2), Symmetry::kAxisymmetric, u, &stress_error, &stress),
            1e-13);
  EXPECT_LT(stress_error, 1e-12);
}

// u = grad h with h harmonic solves Navier's equations without body force for any (E, nu).
double observed_order(Symmetry symmetry, const Field& u) {
  const double e1 = elastic_error(uniform_mesh(0.2), symmetry, u);
  const double e2 = elastic_error(uniform_mesh(0.1), symmetry, u);
  const double e3 = elastic_error(uniform_mesh(0.05), symmetry, u);
  std::printf("L2 errors %.3e %.3e %.3e\n", e1, e2, e3);
  return std::log2(e2 / e3);
}

TEST(FemElement, ElasticSolutionConvergesAtThirdOrderPlaneStrain) {
  // h = e^r cos z.
  const Field u = [](double r, double z) {
    return std::array<double, 2>{std::exp(r) * std::cos(z), -std::exp(r) * std::sin(z)};
  };
  EXPECT_NEAR(observed_order(Symmetry::kPlaneStrain, u), 3.0, 0.3);
}

TEST(FemElement, ElasticSolutionConvergesAtThirdOrderAxisymmetric) {
  // h = 1 / |x - x0|, a point source on the axis above the surface (z0 = 0.4): harmonic in 3D.
  constexpr double kZ0 = 0.4;
  const Field u = [](double r, double z) {
    const double d = std::hypot(r, z - kZ0);
    return std::array<double, 2>{-r / (d * d * d), -(z - kZ0) / (d * d * d)};
  };
  EXPECT_NEAR(observed_order(Symmetry::kAxisymmetric, u), 3.0, 0.3);
}

TEST(FemElement, SurfacePressureLoadsSumToTheResultant) {
  const auto plane = surface_pressure_loads({1.0, 1.5, 2.0}, 3.0, Symmetry::kPlaneStrain);
  EXPECT_NEAR(plane[0], -0.5, 1e-14);  // q L / 6
  EXPECT_NEAR(plane[1], -2.0, 1e-14);  // 2 q L / 3
  const auto axi = surface_pressure_loads({1.0, 1.5, 2.0}, 3.0, Symmetry::kAxisymmetric);
  EXPECT_NEAR(axi[0] + axi[1] + axi[2], -3.0 * std::numbers::pi * (4.0 - 1.0), 1e-12);
}

}  // namespace
}  // namespace granpen::fem
