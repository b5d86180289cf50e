#pragma once
// Force-depth series and the statistics the paper draws from them: ratios of a series to a
// model over the last 80 % of the series (mean +- standard deviation), F_C = F_wet - F_dry on a
// common depth grid, and power-law fits F ~ z^n with standard errors. Pure functions, no IO.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "closedform/wg_malt.hpp"

namespace granpen::compare {

/// The part of a series the paper averages over: "the last 80 % of the time series".
// Section 3.1, Iikawa & Katsuragi (2024).
inline constexpr double kPaperWindowFraction = 0.8;

/// A force-depth series in SI: depth of the cone tip below the initial free surface [m] (rows in
/// time order) and the upward resistive force on the cone [N].
struct Series {
  std::string label;
  std::vector<double> depth;
  std::vector<double> force;
  [[nodiscard]] std::size_t size() const { return depth.size(); }
};

/// Rows with depth > 0 (the tip below the free surface), in order. Throws InputError if the
/// columns differ in length.
Series penetrated(const Series& s);

/// Index of the first row of the last `fraction` of `rows` rows: rows - ceil(fraction rows).
std::size_t window_start(std::size_t rows, double fraction);

struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;          // sample standard deviation (n - 1); 0 for one value
  std::size_t count = 0;
};
MeanSd mean_sd(const std::vector<double>& values);

/// Ratio F(z) / model(z) at every row of the last `fraction` of the penetrated rows, as
/// mean +- sd. Rows where the model is not positive are skipped; throws ComputeError if no row
/// is left.
MeanSd ratio_stats(const Series& s, const std::function<double(double)>& model,
                   double fraction = kPaperWindowFraction);

/// What the ratios need to know of the material and the cone.
struct RatioInputs {
  wgmalt::Cone cone;
  wgmalt::Layer layer;   // phi, rho_g, psi, g (cohesion is taken from the call)
  double K_phi = 0.0;    // the K_phi used (closed form by default)
  double K_c = 0.0;
  double f_theta = 1.0;
};
/// RatioInputs with the closed-form coefficients of wg_malt.hpp.
RatioInputs closed_form_inputs(const wgmalt::Cone& cone, const wgmalt::Layer& layer);

/// MALT: K_phi rho_g psi g V_p(z). Eq. (1), Iikawa & Katsuragi (2024).
double malt_force(const RatioInputs& in, double depth);
/// Eq. (10): f(Theta) K_phi rho_g psi g V_p(z).
double dry_force_eq10(const RatioInputs& in, double depth);
/// Second term of Eq. (11): K_c C' S_p(z), C' = C.
double cohesive_force(const RatioInputs& in, double cohesion, double depth);

/// D_MALT = F_dry / (K_phi rho_g psi g V_p). Eq. (7), Iikawa & Katsuragi (2024).
MeanSd d_malt(const Series& dry, const RatioInputs& in, double fraction = kPaperWindowFraction);
/// D_TS = F_dry / (f(Theta) K_phi rho_g psi g V_p). Eq. (9), Iikawa & Katsuragi (2024).
MeanSd d_ts(const Series& dry, const RatioInputs& in, double fraction = kPaperWindowFraction);
/// D_LB = F_C / (K_c C S_p). Eq. (14), Iikawa & Katsuragi (2024). Needs C > 0.
MeanSd d_lb(const Series& f_c, const RatioInputs& in, double cohesion,
            double fraction = kPaperWindowFraction);

/// F_C(z) = F_wet(z) - F_dry(z) (section 3.2): on the wet series' depths inside the depth range
/// of the dry series, the dry force interpolated linearly. The dry depths must increase strictly
/// (InputError otherwise); throws ComputeError if the ranges do not overlap.
Series difference_on_common_grid(const Series& wet, const Series& dry);

/// Linear interpolation of a series at `depth` (depths increasing); outside: the end values.
double interpolate(const Series& s, double depth);

/// ln F = ln a + n ln z by least squares over the last `fraction` of the rows with z > 0 and
/// F > 0. Standard errors from the residual variance (n - 2 degrees of freedom).
struct PowerLawFit {
  double exponent = 0.0;       // n
  double exponent_se = 0.0;    // standard error of n
  double prefactor = 0.0;      // a [N / m^n]
  double ln_prefactor_se = 0.0;
  double r_squared = 0.0;
  std::size_t points = 0;
};
/// Throws ComputeError with fewer than 3 usable points or no spread in depth.
PowerLawFit fit_power_law(const Series& s, double fraction = kPaperWindowFraction);

}  // namespace granpen::compare
