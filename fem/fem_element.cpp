#include "fem/fem_element.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace granpen::fem {
namespace {

// Dunavant (1985), degree 2: the three points (2/3, 1/6, 1/6), weight 1/3 of the area.
constexpr std::array<GaussPoint, 3> kRule3{{
    {1.0 / 6.0, 1.0 / 6.0, 1.0 / 6.0},
    {2.0 / 3.0, 1.0 / 6.0, 1.0 / 6.0},
    {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0},
}};

// Dunavant (1985), degree 4: two orbits of three points (area weights w_a, w_b).
constexpr double kA1 = 0.445948490915965, kWa = 0.223381589678011;
constexpr double kB1 = 0.091576213509771, kWb = 0.109951743655322;
constexpr std::array<GaussPoint, 6> kRule6{{
    {kA1, kA1, 0.5 * kWa},
    {1.0 - 2.0 * kA1, kA1, 0.5 * kWa},
    {kA1, 1.0 - 2.0 * kA1, 0.5 * kWa},
    {kB1, kB1, 0.5 * kWb},
    {1.0 - 2.0 * kB1, kB1, 0.5 * kWb},
    {kB1, 1.0 - 2.0 * kB1, 0.5 * kWb},
}};

}  // namespace

std::span<const GaussPoint> triangle_rule(int points) {
  if (points == 3) return kRule3;
  if (points == 6) return kRule6;
  throw InputError("quadrature = " + std::to_string(points) + " points must be 3 or 6");
}

ShapeValues p2_shape(double xi, double eta) {
  // Barycentric L0 = 1 - xi - eta, L1 = xi, L2 = eta; vertices L(2L - 1), mid-sides 4 Li Lj.
  const double L0 = 1.0 - xi - eta, L1 = xi, L2 = eta;
  ShapeValues s;
  s.N = {L0 * (2.0 * L0 - 1.0), L1 * (2.0 * L1 - 1.0), L2 * (2.0 * L2 - 1.0),
         4.0 * L0 * L1,         4.0 * L1 * L2,         4.0 * L2 * L0};
  s.dN_dxi = {-(4.0 * L0 - 1.0), 4.0 * L1 - 1.0, 0.0, 4.0 * (L0 - L1), 4.0 * L2, -4.0 * L2};
  s.dN_deta = {-(4.0 * L0 - 1.0), 0.0, 4.0 * L2 - 1.0, -4.0 * L1, 4.0 * L1, 4.0 * (L0 - L2)};
  return s;
}

PointGeometry point_geometry(const std::array<mesh::Point, 6>& x, const GaussPoint& gp,
                             Symmetry symmetry) {
  const ShapeValues s = p2_shape(gp.xi, gp.eta);
  double J00 = 0.0, J01 = 0.0, J10 = 0.0, J11 = 0.0;  // d(r, z)/d(xi, eta)
  PointGeometry g;
  for (int i = 0; i < 6; ++i) {
    J00 += s.dN_dxi[i] * x[i].x;
    J01 += s.dN_deta[i] * x[i].x;
    J10 += s.dN_dxi[i] * x[i].y;
    J11 += s.dN_deta[i] * x[i].y;
    g.r += s.N[i] * x[i].x;
    g.z += s.N[i] * x[i].y;
  }
  const double det = J00 * J11 - J01 * J10;
  if (!(det > 0.0)) throw ComputeError("finite element with det J <= 0 (inverted or degenerate)");
  g.N = s.N;
  for (int i = 0; i < 6; ++i) {
    // (dN/dr, dN/dz) = J^-T (dN/dxi, dN/deta)
    const double dr = (J11 * s.dN_dxi[i] - J10 * s.dN_deta[i]) / det;
    const double dz = (-J01 * s.dN_dxi[i] + J00 * s.dN_deta[i]) / det;
    g.B(0, 2 * i) = dr;
    g.B(1, 2 * i + 1) = dz;
    g.B(3, 2 * i) = dz;
    g.B(3, 2 * i + 1) = dr;
    if (symmetry == Symmetry::kAxisymmetric) g.B(2, 2 * i) = s.N[i] / g.r;
  }
  const double dA = det * gp.weight;
  g.dV = symmetry == Symmetry::kAxisymmetric ? 2.0 * std::numbers::pi * g.r * dA : dA;
  return g;
}

Mat4 elastic_matrix(double E, double nu) {
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = E / (2.0 * (1.0 + nu));
  Mat4 D = Mat4::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) D(i, j) = lambda + (i == j ? 2.0 * mu : 0.0);
  D(3, 3) = mu;
  return D;
}

}  // namespace granpen::fem
