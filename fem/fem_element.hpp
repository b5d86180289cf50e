#pragma once
// The 6-node (quadratic, P2) triangle for plane strain and axial symmetry: shape functions,
// Gauss rules, the strain-displacement matrix and the isotropic elastic matrix.
// Strain and stress vectors are ordered (rr, zz, tt, rz): tt is the hoop component (axial
// symmetry) or the out-of-plane one (plane strain, where its strain is zero); the strain vector
// holds the engineering shear gamma_rz. Tension positive. Zienkiewicz & Taylor (2000), ch. 4-5.
#include <array>
#include <span>

#include <Eigen/Dense>

#include "fem/fem_mesh.hpp"

namespace granpen::fem {

enum class Symmetry { kPlaneStrain, kAxisymmetric };

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Bmat = Eigen::Matrix<double, 4, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

/// A point of a rule on the reference triangle (0,0), (1,0), (0,1); weights sum to 1/2.
struct GaussPoint {
  double xi = 0.0;
  double eta = 0.0;
  double weight = 0.0;
};

/// Symmetric Gauss rules on the triangle: 3 points (degree 2) or 6 points (degree 4).
/// Dunavant (1985). Throws InputError for another count.
std::span<const GaussPoint> triangle_rule(int points);

/// The six shape functions and their reference derivatives at (xi, eta).
struct ShapeValues {
  std::array<double, 6> N{};
  std::array<double, 6> dN_dxi{};
  std::array<double, 6> dN_deta{};
};
ShapeValues p2_shape(double xi, double eta);

/// Geometry of the element at one Gauss point: B (strain = B u_e, u_e = (u_r0, u_z0, u_r1, ...)),
/// the point (r, z), the shape values and the volume weight dV (axial symmetry: 2 pi r dA, the
/// full revolution; plane strain: dA per unit thickness).
struct PointGeometry {
  Bmat B = Bmat::Zero();
  std::array<double, 6> N{};
  double r = 0.0;
  double z = 0.0;
  double dV = 0.0;
};

/// Throws ComputeError if the element is inverted or degenerate (det J <= 0).
PointGeometry point_geometry(const std::array<mesh::Point, 6>& x, const GaussPoint& gp,
                             Symmetry symmetry);

/// Isotropic linear elasticity, (rr, zz, tt, rz) with engineering shear.
Mat4 elastic_matrix(double youngs_modulus, double poisson_ratio);

}  // namespace granpen::fem
