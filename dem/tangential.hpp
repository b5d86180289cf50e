#pragma once
// Tangential sub-model: incremental Mindlin spring with history and a Coulomb cap.
// Eq. (3), Iikawa & Katsuragi (2024); as LIGGGHTS `tangential history` (Kloss et al. 2012):
// the spring displacement is kept in the tangent plane, and while sliding it is rescaled so
// that k_t |s| = mu |F_n| and the dashpot is dropped.
#include "dem/vec3.hpp"

namespace granpen::dem {

/// Advances the spring `s` (history, [m]) by the tangential relative velocity `vt` at the
/// contact point over `dt` and returns the tangential force on i. `n` is the unit normal.
/// `sliding` is set when the Coulomb cap is active.
inline Vec3 tangential_force(Vec3& s, const Vec3& vt, const Vec3& n, double kt, double gt,
                             double mu, double fn, double dt, bool& sliding) {
  s += vt * dt;
  s = tangential_part(s, n);  // the contact plane rotates with the pair
  const double f_max = mu * std::abs(fn);
  const double s2 = dot(s, s);
  const double f_spring2 = kt * kt * s2;
  if (f_spring2 > f_max * f_max) {
    sliding = true;
    if (s2 <= 0.0) return {};
    const double ratio = f_max / std::sqrt(f_spring2);
    s *= ratio;
    return s * (-kt);
  }
  sliding = false;
  return s * (-kt) - vt * gt;
}

}  // namespace granpen::dem
