#include "dem/cone_start.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace granpen::dem {
namespace {

double minimum_image(double d, double len) { return d - len * std::round(d / len); }

constexpr double kClearance = 0.1e-3;  // [m] the suggested gap leaves this much above the grain

}  // namespace

std::optional<ConeOverlap> deepest_cone_overlap(const Particles& p, const ConeGeometry& g,
                                                const Vec3& tip, double lx, double ly) {
  std::optional<ConeOverlap> worst;
  const double top = tip.z + g.top();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    if (p.z[i] + r <= tip.z || p.z[i] - r >= top) continue;  // below the tip or above the cap
    const Vec3 centre{tip.x + minimum_image(p.x[i] - tip.x, lx), tip.y + minimum_image(p.y[i] - tip.y, ly),
                      p.z[i]};
    const double overlap = r - cone_distance(g, tip, centre).distance;
    if (overlap > 0.0 && (!worst || overlap > worst->overlap)) worst = ConeOverlap{i, overlap};
  }
  return worst;
}

double clearing_rise(const Particles& p, const ConeGeometry& g, const Vec3& tip, double lx, double ly) {
  if (!deepest_cone_overlap(p, g, tip, lx, ly)) return 0.0;
  // With the tip above every grain's top nothing touches the cone (it lies above its tip).
  double hi = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) hi = std::max(hi, p.z[i] + p.radius[i] - tip.z);
  double lo = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (deepest_cone_overlap(p, g, {tip.x, tip.y, tip.z + mid}, lx, ly)) lo = mid; else hi = mid;
  }
  return hi;
}

void require_clear_cone_start(const Particles& p, const ConeGeometry& g, const Vec3& tip, double lx,
                              double ly, double gap, double free_surface, const std::string& case_file,
                              const std::string& when) {
  const auto hit = deepest_cone_overlap(p, g, tip, lx, ly);
  if (!hit) return;
  const std::size_t i = hit->index;
  const double rise = clearing_rise(p, g, tip, lx, ly);
  // rounded up to 0.1 mm, with a clearance
  const double needed = std::ceil((gap + rise + kClearance) * 1e4 - 1e-9) * 1e-4;
  throw InputError(
      "the cone's start position overlaps grain id " + std::to_string(p.id[i]) + " (radius " +
      format_number(p.radius[i] * 1e3) + " mm, centre at (" + format_number(p.x[i] * 1e3) + ", " +
      format_number(p.y[i] * 1e3) + ", " + format_number(p.z[i] * 1e3) + ") mm) by " +
      format_number(hit->overlap * 1e3) + " mm " + when + ": the tip starts cone.gap = " +
      format_number(gap * 1e3) + " mm above the free surface (" + format_number(free_surface * 1e3) +
      " mm), below the layer's top grains; start the cone higher: set [cone] gap = \"" +
      format_number(needed * 1e3) + " mm\" (or more) in " + case_file);
}

}  // namespace granpen::dem
