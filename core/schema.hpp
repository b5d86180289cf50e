#pragma once
// Declared parameters: name, unit, default, allowed range and help text in one place, so the
// case-file reader, the command line, --help and the docs all speak of the same thing.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/units.hpp"

namespace granpen {

/// Where a value was written, for messages, the example of a refusal and the JSON echo.
struct ValueSite {
  enum class Form { kFlag, kFileKey };
  Form form = Form::kFlag;
  std::string spelling;   // "--radius" (a flag) or "radius" (a file's key)
  std::string where;      // for a file: "'cone.radius' in case.toml"; empty for a flag
  std::string parameter;  // the name in the JSON echo: "radius", "cone.radius"
  std::string from;       // "--radius", or the file

  static ValueSite flag(std::string_view flag, std::string_view parameter);
  static ValueSite file_key(std::string_view key, std::string where, std::string parameter,
                            std::string file);
  /// The value written the way this site takes it: "--radius 28.6mm", radius = "28.6 mm".
  [[nodiscard]] std::string spell(double number, std::string_view unit) const;
  /// The name shown before " = value" in the unit and range messages.
  [[nodiscard]] std::string shown_name() const;
};

struct ParamSpec {
  std::string_view key;           // TOML key and, with dashes, the CLI flag ("half_angle")
  std::string_view what;          // human name with symbol, used in messages ("half-angle Theta")
  Dimension dim = Dimension::kDimensionless;
  std::string_view shown_unit;    // unit for messages and docs ("deg"); empty: SI
  Range range;                    // allowed values, SI
  std::optional<double> default_si;
  std::string_view help;
  /// The physical range of the problem, SI (empty: any value in `range` is usual). A value
  /// outside is still used, with a warning that names it and suggests a unit that fits.
  Range usual{};

  /// Factor from SI to the shown unit.
  [[nodiscard]] double shown_scale() const;
  /// Checks `value_si` against the range; throws InputError naming the parameter.
  void check(double value_si) const;
  /// Parses text with a unit (a bare number only for 0 or a dimensionless parameter), checks
  /// the range, warns if the value is unusual and records the unit (core/input_units.hpp).
  [[nodiscard]] double parse(std::string_view text, const ValueSite& site) const;
  /// The same, written as the flag --<key> (underscores as dashes).
  [[nodiscard]] double parse(std::string_view text) const;
  /// As parse(), for a value already split into number and unit (a TOML number is bare).
  [[nodiscard]] double accept(const WrittenQuantity& q, std::string_view text,
                              const ValueSite& site) const;
  /// The usual range in readable units ("0.1 mm - 1 m"); empty if none.
  [[nodiscard]] std::string usual_text() const;
  /// One help line: "<help> [unit; range; default]".
  [[nodiscard]] std::string help_line() const;
};

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word`, if any is reasonably close.
std::optional<std::string> nearest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace granpen
