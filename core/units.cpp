#include "core/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace granpen {
namespace {

struct UnitEntry {
  Dimension dim;
  std::string_view symbol;
  double factor;  // SI value of one unit
  bool friendly = true;  // used to show values (aliases such as "cm" or "N/m2" are not)
};

// The first entry of each dimension is its SI unit.
constexpr std::array kUnits{
    UnitEntry{Dimension::kDimensionless, "", 1.0},
    UnitEntry{Dimension::kDimensionless, "%", 0.01, false},
    UnitEntry{Dimension::kLength, "m", 1.0},
    UnitEntry{Dimension::kLength, "mm", 1e-3},
    UnitEntry{Dimension::kLength, "cm", 1e-2, false},
    UnitEntry{Dimension::kLength, "um", 1e-6},
    UnitEntry{Dimension::kLength, "km", 1e3},
    UnitEntry{Dimension::kAngle, "rad", 1.0, false},
    UnitEntry{Dimension::kAngle, "deg", kDegree},
    UnitEntry{Dimension::kPressure, "Pa", 1.0},
    UnitEntry{Dimension::kPressure, "kPa", 1e3},
    UnitEntry{Dimension::kPressure, "MPa", 1e6},
    UnitEntry{Dimension::kPressure, "GPa", 1e9},
    UnitEntry{Dimension::kPressure, "N/m2", 1.0, false},
    UnitEntry{Dimension::kPressure, "kN/m2", 1e3, false},
    UnitEntry{Dimension::kDensity, "kg/m3", 1.0},
    UnitEntry{Dimension::kDensity, "g/cm3", 1e3, false},
    UnitEntry{Dimension::kUnitWeight, "N/m3", 1.0},
    UnitEntry{Dimension::kUnitWeight, "kN/m3", 1e3},
    UnitEntry{Dimension::kAcceleration, "m/s2", 1.0},
    UnitEntry{Dimension::kVelocity, "m/s", 1.0},
    UnitEntry{Dimension::kVelocity, "mm/s", 1e-3},
    UnitEntry{Dimension::kTime, "s", 1.0},
    UnitEntry{Dimension::kTime, "ms", 1e-3},
    UnitEntry{Dimension::kTime, "us", 1e-6},
    UnitEntry{Dimension::kForce, "N", 1.0},
    UnitEntry{Dimension::kForce, "mN", 1e-3},
    UnitEntry{Dimension::kForce, "kN", 1e3},
    UnitEntry{Dimension::kForcePerLength, "N/m", 1.0},
    UnitEntry{Dimension::kForcePerLength, "kN/m", 1e3},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string unit_list(Dimension dim) {
  std::string out;
  for (auto u : accepted_units(dim)) {
    if (u.empty()) continue;
    if (!out.empty()) out += ", ";
    out += u;
  }
  return out.empty() ? std::string("no unit") : out;
}

std::string friendly_quantity(double si, Dimension dim) {
  // The first readable unit that puts the number in [0.1, 1000), else the one nearest that band.
  const UnitEntry* best = nullptr;
  double best_miss = 0.0;
  for (const auto& u : kUnits) {
    if (u.dim != dim || !u.friendly) continue;
    const double v = std::abs(si / u.factor);
    const double miss = v == 0.0 ? 0.0 : std::max({0.0, std::log10(0.1 / v), std::log10(v / 1000.0) + 1e-12});
    if (!best || miss < best_miss) {
      best = &u;
      best_miss = miss;
    }
    if (miss == 0.0) break;
  }
  if (!best) return format_number(si);
  std::string out = format_number(si / best->factor);
  if (!best->symbol.empty()) out.append(" ").append(best->symbol);
  return out;
}

std::string_view dimension_name(Dimension dim) {
  switch (dim) {
    case Dimension::kDimensionless: return "dimensionless number";
    case Dimension::kLength: return "length";
    case Dimension::kAngle: return "angle";
    case Dimension::kPressure: return "pressure";
    case Dimension::kDensity: return "density";
    case Dimension::kUnitWeight: return "unit weight";
    case Dimension::kAcceleration: return "acceleration";
    case Dimension::kVelocity: return "velocity";
    case Dimension::kTime: return "time";
    case Dimension::kForce: return "force";
    case Dimension::kForcePerLength: return "force per length";
  }
  return "quantity";
}

std::vector<std::string_view> accepted_units(Dimension dim) {
  std::vector<std::string_view> out;
  for (const auto& u : kUnits)
    if (u.dim == dim) out.push_back(u.symbol);
  return out;
}

std::string_view si_unit(Dimension dim) { return accepted_units(dim).front(); }

double unit_factor(std::string_view unit, Dimension dim, std::string_view parameter) {
  unit = trim(unit);
  if (unit.empty()) return 1.0;  // a bare number is SI
  if (unit == "°") unit = "deg";
  if (unit == "\u00b5m" || unit == "\u03bcm") unit = "um";
  if (unit == "m/s^2") unit = "m/s2";
  if (unit == "kg/m^3") unit = "kg/m3";
  if (unit == "kN/m^3") unit = "kN/m3";
  if (unit == "N/m^3") unit = "N/m3";
  for (const auto& u : kUnits)
    if (u.dim == dim && u.symbol == unit) return u.factor;
  throw InputError(std::string(parameter) + ": unknown unit '" + std::string(unit) + "' for " +
                   std::string(dimension_name(dim)) + "; use " + unit_list(dim));
}

WrittenQuantity read_quantity(std::string_view text, Dimension dim, std::string_view parameter) {
  const std::string_view s = trim(text);
  if (s.empty()) throw InputError(std::string(parameter) + ": empty value");
  // strtod accepts "inf"/"nan"; from_chars does too, and both are refused below.
  double value = 0.0;
  const char* first = s.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), value);
  if (ec == std::errc::result_out_of_range)
    throw InputError(std::string(parameter) + " = '" + std::string(s) +
                     "' is out of the representable range");
  if (ec != std::errc{} || ptr == first)
    throw InputError(std::string(parameter) + " = '" + std::string(s) +
                     "' is not a number (expected e.g. '1.5" +
                     std::string(accepted_units(dim).size() > 1 ? accepted_units(dim)[1] : "") +
                     "')");
  const std::string_view unit = trim(s.substr(static_cast<std::size_t>(ptr - s.data())));
  const double factor = unit_factor(unit, dim, parameter);
  const double si = value * factor;
  if (!std::isfinite(si))
    throw InputError(std::string(parameter) + " = '" + std::string(s) + "' must be finite");
  return {value, std::string(unit), si};
}

void require_unit(const WrittenQuantity& q, std::string_view text, Dimension dim,
                  std::string_view parameter, std::string_view example) {
  if (!q.unit.empty() || q.number == 0.0 || si_unit(dim).empty()) return;
  std::string msg(parameter);
  msg.append(" = ").append(trim(text)).append(" has no unit; write it with one, e.g. ");
  msg.append(example).append(" (accepted: ").append(unit_list(dim)).append(")");
  throw InputError(msg);
}

double parse_quantity(std::string_view text, Dimension dim, std::string_view parameter) {
  const WrittenQuantity q = read_quantity(text, dim, parameter);
  const auto units = accepted_units(dim);
  std::string example(trim(text));
  if (units.size() > 1) example.append(" ").append(units[1]);
  require_unit(q, text, dim, parameter, example);
  return q.si;
}

}  // namespace granpen
