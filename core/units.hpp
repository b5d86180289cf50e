#pragma once
// Physical quantities at the boundary: SI inside granpen, a unit required at input
// ("28.6mm", "30 deg", "2.1kPa", "15kN/m3"). A dimensional quantity written as a bare number is
// refused, except 0; dimensionless ones are bare numbers. Conversion happens once, at parsing.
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

/// A quantity as written: its number, its unit symbol as typed (empty when bare) and SI value.
struct WrittenQuantity {
  double number = 0.0;
  std::string unit;
  double si = 0.0;
};

/// Splits "<number>[ ]<unit>" and converts it to SI without the unit rule (a bare number is
/// taken as it stands); throws InputError naming `parameter` on a malformed number, a unit of
/// another dimension, or a non-finite value.
WrittenQuantity read_quantity(std::string_view text, Dimension dim, std::string_view parameter);

/// The unit rule: a quantity of a dimension with units, written as a bare number other than 0,
/// is refused: InputError "<parameter> = <text> has no unit; write it with one, e.g. <example>
/// (accepted: m, mm, ...)".
void require_unit(const WrittenQuantity& q, std::string_view text, Dimension dim,
                  std::string_view parameter, std::string_view example);

/// read_quantity, then the unit rule (the example is the number with the dimension's first
/// unit after SI, "28.6 mm").
double parse_quantity(std::string_view text, Dimension dim, std::string_view parameter);

/// The accepted units of `dim`, comma-separated ("m, mm, cm, um, km").
std::string unit_list(Dimension dim);

/// An SI value in a readable unit of its dimension, e.g. 1e-4 m -> "0.1 mm", 0.5236 rad -> "30 deg".
std::string friendly_quantity(double si, Dimension dim);

/// The SI unit symbol of a dimension ("m", "rad", "Pa", ...); empty for dimensionless.
std::string_view si_unit(Dimension dim);

}  // namespace granpen
