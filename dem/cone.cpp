#include "dem/cone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace granpen::dem {
namespace {

struct Closest {
  double d2 = std::numeric_limits<double>::infinity();
  double rho = 0.0, s = 0.0;  // closest profile point
  double t = 0.0;             // segment parameter
  int segment = -1;
};

void consider(Closest& best, int segment, double ar, double as, double br, double bs, double pr,
              double ps) {
  const double er = br - ar, es = bs - as;
  const double len2 = er * er + es * es;
  if (len2 <= 0.0) return;
  const double t = std::clamp(((pr - ar) * er + (ps - as) * es) / len2, 0.0, 1.0);
  const double qr = ar + t * er, qs = as + t * es;
  const double d2 = (pr - qr) * (pr - qr) + (ps - qs) * (ps - qs);
  if (d2 < best.d2) best = {d2, qr, qs, t, segment};
}

}  // namespace

double ConeGeometry::height() const { return radius / std::tan(half_angle); }

ConeDistance cone_distance(const ConeGeometry& g, const Vec3& tip, const Vec3& centre) {
  const double h = g.height();
  const double top = h + g.shaft_length;
  const double dx = centre.x - tip.x, dy = centre.y - tip.y;
  const double rho = std::sqrt(dx * dx + dy * dy);
  const double s = centre.z - tip.z;
  constexpr double kAxisTolerance = 1e-300;
  const double ex = rho > kAxisTolerance ? dx / rho : 1.0;
  const double ey = rho > kAxisTolerance ? dy / rho : 0.0;

  Closest best;
  consider(best, 0, 0.0, 0.0, g.radius, h, rho, s);                   // face
  consider(best, 1, g.radius, h, g.radius, top, rho, s);              // shaft (if L > 0)
  consider(best, 2, g.radius, top, 0.0, top, rho, s);                 // cap

  ConeDistance out;
  switch (best.segment) {
    case 0: out.feature = best.t <= 0.0 ? ConeFeature::kTip
                          : best.t >= 1.0 ? ConeFeature::kRim : ConeFeature::kFace; break;
    case 1: out.feature = best.t <= 0.0 ? ConeFeature::kRim
                          : best.t >= 1.0 ? ConeFeature::kTopEdge : ConeFeature::kShaft; break;
    default: out.feature = best.t <= 0.0 ? (g.shaft_length > 0.0 ? ConeFeature::kTopEdge
                                                                  : ConeFeature::kRim)
                                         : ConeFeature::kCap; break;
  }
  out.point = {tip.x + best.rho * ex, tip.y + best.rho * ey, tip.z + best.s};
  const bool inside = s >= 0.0 && s <= top && rho <= (s <= h ? s * std::tan(g.half_angle) : g.radius);
  const double d = std::sqrt(best.d2);
  if (!inside && d > 0.0) {
    out.distance = d;
    out.normal = (centre - out.point) * (1.0 / d);
  } else {
    // Centre inside the solid (or on its surface): outward normal of the nearest segment.
    out.distance = -d;
    const double c = std::cos(g.half_angle), sn = std::sin(g.half_angle);
    double nr = 0.0, ns = 0.0;
    if (best.segment == 0) { nr = c; ns = -sn; }
    else if (best.segment == 1) { nr = 1.0; }
    else { ns = 1.0; }
    out.normal = {nr * ex, nr * ey, ns};
  }
  return out;
}

double cone_volume_below(const ConeGeometry& g, double depth) {
  const double h = g.height();
  const double t2 = std::tan(g.half_angle) * std::tan(g.half_angle);
  if (depth <= 0.0) return 0.0;
  if (depth <= h) return std::numbers::pi / 3.0 * depth * depth * depth * t2;
  const double z = std::min(depth, g.top());
  return std::numbers::pi / 3.0 * h * h * h * t2 + std::numbers::pi * g.radius * g.radius * (z - h);
}

}  // namespace granpen::dem
