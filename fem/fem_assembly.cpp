#include "fem/fem_assembly.hpp"

#include <cmath>
#include <numbers>

namespace granpen::fem {

Vec4 InitialStress::at(double z) const {
  const double depth = z < 0.0 ? -z : 0.0;
  const double szz = -(surcharge + unit_weight * depth);
  Vec4 s;
  s << k0 * szz, szz, k0 * szz, 0.0;
  return s;
}

PointState update_point(const MohrCoulomb& m, const Mat4& D, const Vec4& initial_stress,
                        const Vec4& strain, const Vec4& committed_plastic_strain,
                        Mat4* tangent) {
  const Vec4 trial = initial_stress + D * (strain - committed_plastic_strain);
  const ReturnResult r = return_map(m, trial);
  PointState s;
  s.stress = r.stress;
  s.region = r.region;
  // Plastic strain increment D^-1 (trial - stress).
  s.plastic_strain = committed_plastic_strain;
  if (r.region != ReturnRegion::kElastic) s.plastic_strain += D.ldlt().solve(trial - r.stress);
  if (tangent != nullptr)
    *tangent = r.region == ReturnRegion::kElastic ? D : Mat4(return_map_derivative(m, trial) * D);
  return s;
}

double equivalent_plastic_strain(const Vec4& e) {
  const double shear = 0.5 * e(3);
  return std::sqrt(2.0 / 3.0 * (e(0) * e(0) + e(1) * e(1) + e(2) * e(2) + 2.0 * shear * shear));
}

void element_response(const ElementInput& in, const Vec12& ue, std::span<const Vec4> committed,
                      Vec12& f, Mat12* K, std::span<PointState> states) {
  f.setZero();
  if (K != nullptr) K->setZero();
  Mat4 C;
  for (std::size_t q = 0; q < in.rule.size(); ++q) {
    const PointGeometry g = point_geometry(in.x, in.rule[q], in.symmetry);
    const Vec4 strain = g.B * ue;
    const PointState s = update_point(*in.material, *in.elastic, in.initial.at(g.z), strain,
                                      committed[q], K != nullptr ? &C : nullptr);
    f.noalias() += g.B.transpose() * s.stress * g.dV;
    if (K != nullptr) K->noalias() += g.B.transpose() * C * g.B * g.dV;
    if (!states.empty()) states[q] = s;
  }
}

void element_weight(const ElementInput& in, Vec12& f_ext) {
  for (const GaussPoint& gp : in.rule) {
    const PointGeometry g = point_geometry(in.x, gp, in.symmetry);
    for (std::size_t i = 0; i < 6; ++i)
      f_ext(static_cast<Eigen::Index>(2 * i + 1)) -= in.initial.unit_weight * g.N[i] * g.dV;
  }
}

std::array<double, 3> surface_pressure_loads(const std::array<double, 3>& r, double q,
                                             Symmetry symmetry) {
  // 1D quadratic shape functions on s in [-1, 1]; 3-point Gauss-Legendre (exact to degree 5).
  constexpr double kG = 0.774596669241483;  // sqrt(3/5)
  constexpr std::array<double, 3> kS{-kG, 0.0, kG};
  constexpr std::array<double, 3> kW{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  std::array<double, 3> load{0.0, 0.0, 0.0};
  const double half_length = 0.5 * std::abs(r[2] - r[0]);
  for (std::size_t k = 0; k < 3; ++k) {
    const double s = kS[k];
    const std::array<double, 3> N{0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0)};
    const double rr = N[0] * r[0] + N[1] * r[1] + N[2] * r[2];
    const double w = kW[k] * half_length *
                     (symmetry == Symmetry::kAxisymmetric ? 2.0 * std::numbers::pi * rr : 1.0);
    for (std::size_t i = 0; i < 3; ++i) load[i] -= q * N[i] * w;
  }
  return load;
}

}  // namespace granpen::fem
