#include "compare/series.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace granpen::compare {
namespace {

void require_same_length(const Series& s) {
  if (s.depth.size() != s.force.size())
    throw InputError("series '" + s.label + "': " + std::to_string(s.depth.size()) +
                     " depths but " + std::to_string(s.force.size()) + " forces");
}

void require_fraction(double fraction) {
  require_in_range("averaging window fraction", fraction, Range::open_closed(0.0, 1.0));
}

// Minimum number of points for a straight-line fit with a residual variance.
constexpr std::size_t kMinFitPoints = 3;

}  // namespace

Series penetrated(const Series& s) {
  require_same_length(s);
  Series out;
  out.label = s.label;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.depth[i] > 0.0) {
      out.depth.push_back(s.depth[i]);
      out.force.push_back(s.force[i]);
    }
  }
  return out;
}

std::size_t window_start(std::size_t rows, double fraction) {
  require_fraction(fraction);
  const auto kept = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(rows) - 1e-9));
  return rows - std::min(rows, kept);
}

MeanSd mean_sd(const std::vector<double>& values) {
  MeanSd m;
  m.count = values.size();
  if (values.empty()) return m;
  // Two-pass mean and variance (the values are O(1) ratios; no cancellation concern).
  double sum = 0.0;
  for (double v : values) sum += v;
  m.mean = sum / static_cast<double>(values.size());
  if (values.size() > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.sd = std::sqrt(ss / static_cast<double>(values.size() - 1));
  }
  return m;
}

MeanSd ratio_stats(const Series& s, const std::function<double(double)>& model, double fraction) {
  const Series p = penetrated(s);
  std::vector<double> ratios;
  for (std::size_t i = window_start(p.size(), fraction); i < p.size(); ++i) {
    const double m = model(p.depth[i]);
    if (m > 0.0 && std::isfinite(m)) ratios.push_back(p.force[i] / m);
  }
  if (ratios.empty())
    throw ComputeError("series '" + s.label + "': no penetrated row with a positive model force " +
                       "in the last " + format_number(100.0 * fraction) + " % of the series");
  return mean_sd(ratios);
}

RatioInputs closed_form_inputs(const wgmalt::Cone& cone, const wgmalt::Layer& layer) {
  const wgmalt::Coefficients k = wgmalt::coefficients(cone, layer);
  return {cone, layer, k.K_phi, k.K_c, k.f_theta};
}

double malt_force(const RatioInputs& in, double depth) {
  const wgmalt::Penetration p = wgmalt::penetration(in.cone, depth);
  return in.K_phi * in.layer.density * in.layer.packing_fraction * in.layer.gravity * p.V_p;
}

double dry_force_eq10(const RatioInputs& in, double depth) {
  return in.f_theta * malt_force(in, depth);
}

double cohesive_force(const RatioInputs& in, double cohesion, double depth) {
  return in.K_c * cohesion * wgmalt::penetration(in.cone, depth).S_p;
}

MeanSd d_malt(const Series& dry, const RatioInputs& in, double fraction) {
  return ratio_stats(dry, [&](double z) { return malt_force(in, z); }, fraction);
}

MeanSd d_ts(const Series& dry, const RatioInputs& in, double fraction) {
  return ratio_stats(dry, [&](double z) { return dry_force_eq10(in, z); }, fraction);
}

MeanSd d_lb(const Series& f_c, const RatioInputs& in, double cohesion, double fraction) {
  require_in_range("attraction stress C (for D_LB)", cohesion, Range::positive(), 1.0, "Pa");
  return ratio_stats(f_c, [&](double z) { return cohesive_force(in, cohesion, z); }, fraction);
}

double interpolate(const Series& s, double depth) {
  if (s.depth.empty()) throw ComputeError("series '" + s.label + "' is empty");
  if (depth <= s.depth.front()) return s.force.front();
  if (depth >= s.depth.back()) return s.force.back();
  const auto it = std::upper_bound(s.depth.begin(), s.depth.end(), depth);
  const std::size_t j = static_cast<std::size_t>(it - s.depth.begin());
  const double t = (depth - s.depth[j - 1]) / (s.depth[j] - s.depth[j - 1]);
  return s.force[j - 1] + t * (s.force[j] - s.force[j - 1]);
}

Series difference_on_common_grid(const Series& wet, const Series& dry) {
  require_same_length(wet);
  require_same_length(dry);
  for (std::size_t i = 1; i < dry.size(); ++i) {
    if (!(dry.depth[i] > dry.depth[i - 1]))
      throw InputError("dry series '" + dry.label + "': depths must increase strictly (row " +
                       std::to_string(i + 1) + ": " + format_number(dry.depth[i]) + " m after " +
                       format_number(dry.depth[i - 1]) + " m)");
  }
  if (dry.size() < 2) throw ComputeError("dry series '" + dry.label + "' has fewer than 2 rows");
  Series out;
  out.label = wet.label + " - " + dry.label;
  for (std::size_t i = 0; i < wet.size(); ++i) {
    const double z = wet.depth[i];
    if (z < dry.depth.front() || z > dry.depth.back()) continue;
    out.depth.push_back(z);
    out.force.push_back(wet.force[i] - interpolate(dry, z));
  }
  if (out.depth.empty())
    throw ComputeError("wet series '" + wet.label + "' and dry series '" + dry.label +
                       "' share no depth range");
  return out;
}

PowerLawFit fit_power_law(const Series& s, double fraction) {
  const Series p = penetrated(s);
  std::vector<double> x, y;
  for (std::size_t i = window_start(p.size(), fraction); i < p.size(); ++i) {
    if (p.force[i] > 0.0) {
      x.push_back(std::log(p.depth[i]));
      y.push_back(std::log(p.force[i]));
    }
  }
  const std::size_t n = x.size();
  if (n < kMinFitPoints)
    throw ComputeError("series '" + s.label + "': " + std::to_string(n) +
                       " rows with z > 0 and F > 0 in the fit window; a power-law fit needs " +
                       std::to_string(kMinFitPoints));
  const double xm = mean_sd(x).mean, ym = mean_sd(y).mean;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - xm) * (x[i] - xm);
    sxy += (x[i] - xm) * (y[i] - ym);
    syy += (y[i] - ym) * (y[i] - ym);
  }
  if (!(sxx > 0.0)) throw ComputeError("series '" + s.label + "': no spread in depth to fit");
  PowerLawFit f;
  f.points = n;
  f.exponent = sxy / sxx;
  const double intercept = ym - f.exponent * xm;
  f.prefactor = std::exp(intercept);
  double rss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - intercept - f.exponent * x[i];
    rss += r * r;
  }
  const double s2 = rss / static_cast<double>(n - 2);
  f.exponent_se = std::sqrt(s2 / sxx);
  f.ln_prefactor_se = std::sqrt(s2 * (1.0 / static_cast<double>(n) + xm * xm / sxx));
  f.r_squared = syy > 0.0 ? 1.0 - rss / syy : 1.0;
  return f;
}

}  // namespace granpen::compare
