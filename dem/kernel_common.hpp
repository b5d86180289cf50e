#pragma once
// What the DEM engine's kernels share (dem/pair_kernel.cpp, dem/wall_kernel.cpp,
// dem/integrator.cpp, dem/neighbour_list.cpp, dem/system.cpp): the rolling-torque dispatch of
// one contact, the engine's constants and the periodic minimum image. Internal to the engine.
#include "dem/rolling.hpp"
#include "dem/system.hpp"
#include "dem/vec3.hpp"

namespace granpen::dem {

// The rolling torque of one contact (Jiang, Eq. 5, LIGGGHTS epsd3 or cdt), with its spring
// history hr[0..2] loaded and stored (cdt: none); shared by particle-particle and particle-wall
// contacts. `inertia` is only used by epsd3.
template <RollingModel R>
inline Vec3 rolling_torque(double* hr, const Vec3& wr, const Vec3& nrm, const ContactModel& m,
                           double r_eff, double kn, double gn, double inertia, double fn,
                           double dt) {
  if constexpr (R == RollingModel::kCdt) {  // no history: hr is not touched
    (void)hr; (void)nrm; (void)kn; (void)gn; (void)inertia; (void)dt;
    return cdt_rolling_torque(wr, m.epsd3.mu_r, r_eff, fn);
  } else {
    Vec3 th{hr[0], hr[1], hr[2]};
    bool lim = false;
    Vec3 mr;
    if constexpr (R == RollingModel::kJiang) {
      mr = jiang_rolling_torque(th, wr, nrm, m.chi, r_eff, kn, gn, fn, dt, lim);
    } else {
      mr = epsd3_rolling_torque(th, wr, nrm, m.epsd3, r_eff, kn, inertia, fn, dt, lim);
    }
    hr[0] = th.x; hr[1] = th.y; hr[2] = th.z;
    return mr;
  }
}

inline constexpr double kInertiaFactor = 0.4;  // I = 2/5 m r^2 (solid sphere)
inline constexpr double kMaxSpeed = 20.0;      // [m/s] a grain faster than this is a blow-up
inline constexpr int kForceComponents = 6;     // fx fy fz tx ty tz per pair slot and per row sum
// The minimum-image difference of a periodic coordinate (|d| < len assumed).
inline double wrap_delta(double d, double len) {
  if (d > 0.5 * len) return d - len;
  if (d < -0.5 * len) return d + len;
  return d;
}

}  // namespace granpen::dem
