#include "compare/verdict.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "core/error.hpp"

namespace granpen::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) { return format_number(v); }

std::string band_text(double lo, double hi) { return num(lo) + " to " + num(hi); }

// What the reference of a case is called in the table.
std::string reference_name(const CaseResult& c) {
  if (c.spec.dem_case) return "DEM";
  return "reference";
}

// Why the reference cannot speak for a continuum, or "" when it can (or its grain size is not
// known: then the caller notes that the scale was not checked).
std::string scale_problem(const CaseResult& c, const VerdictPolicy& p) {
  if (!c.grain_diameter || !(*c.grain_diameter > 0.0)) return {};
  const double scale = c.spec.cone.radius / *c.grain_diameter;
  if (scale >= p.min_scale) return {};
  const std::string rd = format_number(std::round(scale * 100.0) / 100.0);
  return "the cone radius is only " + rd + " grain diameters (R/d = " + rd + ", below " +
         num(p.min_scale) + "): a few grain contacts carry the force, not a continuum";
}

struct Builder {
  const CaseResult& c;
  const VerdictPolicy& policy;
  std::vector<Verdict>& out;

  // A ratio whose continuum value is 1; `net` is the slip-line net it uses, if any.
  void ratio(const std::string& comparison, const std::string& quantity, double cohesion,
             const std::optional<MeanSd>& m, const std::optional<SliplineCoefficients>* net,
             const std::string& net_error) {
    Verdict v = start(comparison, quantity, cohesion);
    v.target = 1.0;
    v.lo = 1.0 - policy.ratio_tolerance;
    v.hi = 1.0 + policy.ratio_tolerance;
    v.tolerance = "1 +- " + num(100.0 * policy.ratio_tolerance) + " %";
    v.spread_kind = "standard deviation along the averaging window";
    std::string uncertified;
    if (net && !*net) {
      finish_missing(v, "the slip-line net could not be built" +
                            (net_error.empty() ? std::string() : ": " + net_error));
      return;
    }
    if (net && !(*net)->note.empty()) uncertified = "the slip-line net is not certified: " + (*net)->note;
    if (!m) {
      finish_missing(v, "the ratio could not be computed (see the case's notes)");
      return;
    }
    v.value = m->mean;
    v.spread = m->sd;
    finish(v, uncertified);
  }

  // A power-law exponent against the exponent of the model curve on the same depths.
  void exponent(const std::string& comparison, const std::string& quantity, double cohesion,
                const std::optional<PowerLawFit>& fit, const Series* series,
                const std::function<double(double)>& model) {
    Verdict v = start(comparison, quantity, cohesion);
    v.spread_kind = "standard error of the fit";
    v.tolerance = "model +- " + num(policy.exponent_tolerance);
    std::optional<PowerLawFit> model_fit;
    if (series) {
      Series s;
      s.depth = series->depth;
      s.force.reserve(s.depth.size());
      for (double z : s.depth) s.force.push_back(model(z));
      try {
        model_fit = fit_power_law(s, window);
      } catch (const ComputeError&) {
      }
    }
    if (!fit || !model_fit) {
      finish_missing(v, "the exponent could not be fitted (see the case's notes)");
      return;
    }
    v.target = model_fit->exponent;
    v.lo = v.target - policy.exponent_tolerance;
    v.hi = v.target + policy.exponent_tolerance;
    v.value = fit->exponent;
    v.spread = fit->exponent_se;
    finish(v, "");
  }

  double window = kPaperWindowFraction;

 private:
  Verdict start(const std::string& comparison, const std::string& quantity, double cohesion) const {
    Verdict v;
    v.case_name = c.spec.name;
    v.comparison = comparison;
    v.quantity = quantity;
    v.cohesion = cohesion;
    return v;
  }

  void finish_missing(Verdict& v, const std::string& why) {
    v.computed = false;
    v.value = kNaN;
    v.spread = kNaN;
    v.outcome = Outcome::kInconclusive;
    v.reason = why;
    out.push_back(std::move(v));
  }

  void finish(Verdict& v, const std::string& uncertified) {
    const Outcome by_value = judge(v.value, v.spread, v.lo, v.hi);
    const std::string spread = band_text(v.value - v.spread, v.value + v.spread);
    const std::string band = band_text(v.lo, v.hi);
    std::string blockers = scale_problem(c, policy);
    if (!uncertified.empty()) blockers += (blockers.empty() ? "" : "; ") + uncertified;
    if (!blockers.empty()) {
      v.outcome = Outcome::kInconclusive;
      v.reason = blockers + " (the values alone would " +
                 (by_value == Outcome::kInconclusive ? std::string("be inconclusive")
                                                     : std::string(outcome_name(by_value))) +
                 ")";
    } else {
      v.outcome = by_value;
      switch (by_value) {
        case Outcome::kAgree:
          v.reason = "the measured range " + spread + " lies inside the band " + band;
          break;
        case Outcome::kDisagree:
          v.reason = "the whole measured range " + spread + " lies " +
                     (v.value > v.hi ? "above" : "below") + " the band " + band;
          break;
        case Outcome::kInconclusive:
          v.reason = std::isfinite(v.value) && std::isfinite(v.spread)
                         ? "the measured range " + spread + " reaches across an end of the band " +
                               band + ": the spread is too large to decide"
                         : "the measured value is not a finite number";
          break;
      }
      if (!c.grain_diameter) v.reason += "; the grain size is not known, so the scale R/d was not checked";
    }
    out.push_back(std::move(v));
  }
};

}  // namespace

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::kAgree: return "agree";
    case Outcome::kDisagree: return "disagree";
    case Outcome::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

Outcome judge(double value, double spread, double lo, double hi) {
  if (!std::isfinite(value) || !std::isfinite(spread) || spread < 0.0) return Outcome::kInconclusive;
  const double a = value - spread, b = value + spread;
  if (a >= lo && b <= hi) return Outcome::kAgree;
  if (b < lo || a > hi) return Outcome::kDisagree;
  return Outcome::kInconclusive;
}

std::vector<Verdict> study_verdicts(const StudyResult& r) {
  std::vector<Verdict> out;
  const VerdictPolicy& policy = r.study.verdict;
  for (const CaseResult& c : r.cases) {
    Builder b{c, policy, out};
    b.window = r.study.window_fraction;
    const std::string ref = reference_name(c);
    const std::string rough = "slip-line net with the cone friction mu_og = " + num(c.rough_wall_friction);
    if (c.runs.empty()) continue;
    const RunResult& dry = c.runs.front();
    b.ratio(ref + " dry force vs WG-MALT, Eq. (10)", "D_TS", 0.0, c.d_ts, nullptr, "");
    b.ratio(ref + " dry force vs MALT, Eq. (1), without the cone-angle factor f(Theta)", "D_MALT",
            0.0, c.d_malt, nullptr, "");
    b.ratio(ref + " dry force vs the slip-line net, smooth cone", "D_TS (slip line)", 0.0,
            c.d_ts_slipline, &c.slipline, c.slipline_error);
    if (c.rough_wall_friction != c.spec.wall_friction)
      b.ratio(ref + " dry force vs the " + rough, "D_TS (slip line, mu_og)", 0.0,
              c.d_ts_slipline_rough, &c.slipline_rough, c.slipline_rough_error);
    b.exponent("growth of the " + ref + " dry force with depth, F ~ z^n, vs Eq. (10)'s", "n(F_dry)",
               0.0, dry.fit, &dry.force, [&](double z) { return dry_force_eq10(c.closed, z); });
    for (std::size_t i = 1; i < c.runs.size(); ++i) {
      const RunResult& w = c.runs[i];
      const double C = w.cohesion;
      const std::string at = " (C = " + num(C) + " Pa)";
      b.ratio(ref + " cohesive force F_C = F_wet - F_dry vs K_c C' S_p, Eq. (14)" + at, "D_LB", C,
              w.d_lb, nullptr, "");
      b.ratio(ref + " F_C vs the smooth slip-line net's K_c" + at, "D_LB (slip line)", C,
              w.d_lb_slipline, &c.slipline, c.slipline_error);
      if (c.rough_wall_friction != c.spec.wall_friction)
        b.ratio(ref + " F_C vs the K_c of the " + rough + at, "D_LB (slip line, mu_og)", C,
                w.d_lb_slipline_rough, &c.slipline_rough, c.slipline_rough_error);
      b.ratio(ref + " wet force vs WG-MALT, Eq. (11)" + at, "F_wet / Eq. (11)", C, w.wet_ratio,
              nullptr, "");
      b.exponent("growth of the " + ref + " F_C with depth vs K_c C' S_p's" + at, "n(F_C)", C,
                 w.fit_f_c, w.f_c ? &*w.f_c : nullptr,
                 [&](double z) { return cohesive_force(c.closed, C, z); });
    }
  }
  return out;
}

std::string verdict_summary(const std::vector<Verdict>& v) {
  std::size_t n[3] = {0, 0, 0};
  for (const auto& x : v) ++n[static_cast<int>(x.outcome)];
  std::string s = std::to_string(v.size()) + " comparisons: " + std::to_string(n[0]) + " agree, " +
                  std::to_string(n[1]) + " disagree, " + std::to_string(n[2]) + " inconclusive.";
  if (n[2] == v.size() && !v.empty())
    s += " No comparison can decide whether the continuum answers hold for this reference.";
  return s;
}

}  // namespace granpen::compare
