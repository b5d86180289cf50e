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

struct ParamSpec {
  std::string_view key;           // TOML key and, with dashes, the CLI flag ("half_angle")
  std::string_view what;          // human name with symbol, used in messages ("half-angle Theta")
  Dimension dim = Dimension::kDimensionless;
  std::string_view shown_unit;    // unit for messages and docs ("deg"); empty: SI
  Range range;                    // allowed values, SI
  std::optional<double> default_si;
  std::string_view help;

  /// Factor from SI to the shown unit.
  [[nodiscard]] double shown_scale() const;
  /// Checks `value_si` against the range; throws InputError naming the parameter.
  void check(double value_si) const;
  /// Parses text with optional unit, then checks it.
  [[nodiscard]] double parse(std::string_view text) const;
  /// One help line: "<help> [unit; range; default]".
  [[nodiscard]] std::string help_line() const;
};

/// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `word`, if any is reasonably close.
std::optional<std::string> nearest(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace granpen
