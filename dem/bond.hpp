#pragma once
// Cohesive liquid-bridge bond of Eq. (6), Iikawa & Katsuragi (2024), after Tsuji et al. (1992):
// a constant attraction C (r_i + r_j)^2 / mu_gg while in contact; after the pair separates it
// decays linearly to zero over Delta x (r_i + r_j) (Delta x = 0.1 of the pair's mean diameter
// r_i + r_j); zero on approach. Needs one state per pair: whether the bridge exists.
namespace granpen::dem {

struct BondParams {
  double c_over_mu = 0.0;  // C / mu_gg [Pa]
  double range = 0.1;      // Delta x
};

/// Attractive force magnitude (>= 0) on the pair. `gap` = |x_i - x_j| - (r_i + r_j) (negative
/// in contact), `vn` = (v_i - v_j) . n (> 0 separating). `bonded` is the pair's state: set on
/// contact, cleared when the gap exceeds the reach.
inline double bond_force(const BondParams& p, double r_sum, double gap, double vn, double& bonded) {
  const double f0 = p.c_over_mu * r_sum * r_sum;
  if (gap <= 0.0) {
    bonded = 1.0;
    return f0;
  }
  const double reach = p.range * r_sum;
  if (bonded == 0.0 || gap >= reach) {
    bonded = 0.0;
    return 0.0;
  }
  if (vn <= 0.0) return 0.0;  // approach: no attraction
  return f0 * (1.0 - gap / reach);
}

}  // namespace granpen::dem
