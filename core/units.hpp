#pragma once
// Physical quantities at the boundary: SI inside granpen, unit suffixes accepted at input
// ("28.6mm", "30 deg", "2.1kPa", "15kN/m3"). Conversion happens once, when input is parsed.
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace granpen {

/// Standard gravity used by the reference paper (Iikawa & Katsuragi 2024 use g = 9.8 m/s^2).
inline constexpr double kPaperGravity = 9.8;

/// Degrees to radians.
inline constexpr double kDegree = std::numbers::pi / 180.0;

enum class Dimension {
  kDimensionless,
  kLength,
  kAngle,
  kPressure,      // stress, cohesion, modulus
  kDensity,       // mass per volume
  kUnitWeight,    // weight per volume
  kAcceleration,
  kVelocity,
  kTime,
  kForce,
  kForcePerLength,
};

/// Human name of a dimension ("length", "angle", ...).
std::string_view dimension_name(Dimension dim);

/// The units accepted for a dimension, the SI one first.
std::vector<std::string_view> accepted_units(Dimension dim);

/// Factor that turns one `unit` into SI; throws InputError naming `parameter` if the unit is
/// not one of the accepted units of `dim`.
double unit_factor(std::string_view unit, Dimension dim, std::string_view parameter);

/// Parses "<number>[ ]<unit>" (a bare number is SI) into SI; throws InputError naming
/// `parameter` on a malformed number, a unit of another dimension, or a non-finite value.
double parse_quantity(std::string_view text, Dimension dim, std::string_view parameter);

/// The SI unit symbol of a dimension ("m", "rad", "Pa", ...); empty for dimensionless.
std::string_view si_unit(Dimension dim);

}  // namespace granpen
