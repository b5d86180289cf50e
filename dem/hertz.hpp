#pragma once
// Normal sub-model: Hertz spring with viscous damping from the restitution coefficient, and the
// coefficients of the Mindlin tangential spring that share its contact radius.
// Eqs. (3)-(4), Iikawa & Katsuragi (2024); the same formulas as LIGGGHTS `model hertz`
// (Kloss et al. 2012); Hertz (1882), Mindlin & Deresiewicz (1953).
#include <cmath>
#include <numbers>

namespace granpen::dem {

/// Effective elastic constants of a pair of materials (E, nu) and (E, nu): the same here, the
/// floor and the cone have the particles' elastic constants.
struct ElasticPair {
  double e_eff = 0.0;  // E* = 1 / ((1-nu1^2)/E1 + (1-nu2^2)/E2)
  double g_eff = 0.0;  // G* = 1 / (2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2)
  // Precomputed for the contact kernel: 2 sqrt(5/6) sqrt(2 E*) and 2 sqrt(5/6) sqrt(8 G*), so
  // that gamma_n, gamma_t cost one square root per contact instead of two.
  double damp_n = 0.0, damp_t = 0.0;
};

inline ElasticPair elastic_pair(double youngs, double poisson) {
  constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;  // 2 sqrt(5/6)
  const double e = youngs / (2.0 * (1.0 - poisson * poisson));
  const double g = youngs / (4.0 * (2.0 - poisson) * (1.0 + poisson));
  return {e, g, kTwoSqrtFiveSixths * std::sqrt(2.0 * e), kTwoSqrtFiveSixths * std::sqrt(8.0 * g)};
}

/// xi = ln e / sqrt(ln^2 e + pi^2) (negative for e < 1); Eq. (4), Iikawa & Katsuragi (2024).
inline double damping_xi(double restitution) {
  const double l = std::log(restitution);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// Spring and dashpot coefficients at overlap delta.
struct HertzCoefficients {
  double kn = 0.0;   // normal stiffness 4/3 E* sqrt(r* delta)
  double kt = 0.0;   // tangential stiffness 8 G* sqrt(r* delta)
  double gn = 0.0;   // normal damping -2 sqrt(5/6) xi sqrt(S_n m*) (>= 0)
  double gt = 0.0;   // tangential damping -2 sqrt(5/6) xi sqrt(S_t m*) (>= 0)
};

/// Eq. (4), Iikawa & Katsuragi (2024): k_n, k_t, gamma_n, gamma_t for overlap `delta` > 0,
/// effective radius `r_eff`, effective mass `m_eff`.
inline HertzCoefficients hertz_coefficients(const ElasticPair& el, double xi, double r_eff,
                                            double m_eff, double delta) {
  // S_n = 2 E* a, S_t = 8 G* a with a = sqrt(r* delta): sqrt(S m*) = sqrt(2 E*) sqrt(a m*).
  const double a = std::sqrt(r_eff * delta);
  const double sq = -xi * std::sqrt(a * m_eff);
  return {4.0 / 3.0 * el.e_eff * a, 8.0 * el.g_eff * a, el.damp_n * sq, el.damp_t * sq};
}

/// Eq. (3), Iikawa & Katsuragi (2024): normal force magnitude on i along n (n points from j to
/// i; positive = repulsive). `vn` = (v_i - v_j) . n, negative while approaching. As in
/// LIGGGHTS (no limitForce), the damping may make the force slightly attractive at the end of
/// an impact.
inline double hertz_normal_force(const HertzCoefficients& c, double delta, double vn) {
  return c.kn * delta - c.gn * vn;
}

}  // namespace granpen::dem
