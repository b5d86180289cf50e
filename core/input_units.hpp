#pragma once
// What each dimensional input was read as: the number and unit as written, the SI value and
// where it came from (a flag, a file, a CSV header). Recorded while input is parsed, echoed as
// "input_units" in the JSON summaries; warnings about unusual values are printed once each.
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granpen {

struct InputUnit {
  std::string parameter;  // "radius", "cone.radius", "depth column 'depth (mm)'"
  std::string from;       // "--radius", "case.toml", "header of curve.csv", "--depth-unit"
  std::string written;    // as the user wrote it ("28.6mm", "0", "depth (mm)")
  std::string unit;       // the unit taken ("mm"); empty for a bare 0
  double si = 0.0;        // SI value (for a CSV column: the factor to SI)
  std::string si_unit;    // "m"
};

/// The inputs of this process (one command). Thread-safe.
class InputUnitLog {
 public:
  static InputUnitLog& instance();
  void record(InputUnit u);
  /// Prints "warning: <line>" on stderr unless that line was printed before.
  void warn(const std::string& line);
  /// {"<parameter>": {"written", "unit", "si", "si_unit", "from"}, ...}; a parameter read from
  /// two places is keyed "<parameter> (<from>)" the second time.
  [[nodiscard]] nlohmann::json json() const;
  [[nodiscard]] std::vector<std::string> warnings() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<InputUnit> inputs_;
  std::vector<std::string> warnings_;
};

/// InputUnitLog::instance().json(): the "input_units" object of a JSON summary.
nlohmann::json input_units_json();

}  // namespace granpen
