#include "compare/reference_io.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/input_units.hpp"
#include "core/units.hpp"

namespace granpen::compare {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// Column index: the named one, else the first candidate present (exact header match first,
// then the header's name part).
std::size_t pick_column(const std::vector<std::string>& names, const std::string& wanted,
                        const std::vector<std::string>& candidates, const std::string& role,
                        const std::string& source) {
  auto find = [&](const std::string& n) -> std::optional<std::size_t> {
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == n) return j;
    return std::nullopt;
  };
  if (!wanted.empty()) {
    if (auto j = find(wanted)) return *j;
    throw InputError(source + ": no " + role + " column '" + wanted + "' (columns: " +
                     join(names) + ")");
  }
  for (const auto& c : candidates)
    if (auto j = find(c)) return *j;
  auto lower = [](std::string s) {
    for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return s;
  };
  for (const auto& c : candidates)
    for (std::size_t j = 0; j < names.size(); ++j)
      if (lower(split_header(names[j]).name) == lower(c)) return j;
  throw InputError(source + ": no " + role + " column found (tried " + join(candidates) +
                   "; columns: " + join(names) + "); name it with depth_column / force_column");
}

double column_factor(const std::string& field, const std::string& unit_override, Dimension dim,
                     const std::string& role, const std::string& source) {
  return take_column_unit(field, unit_override, dim, role + "_unit", source, role).factor;
}

Series finish(Series s, const ReferenceFormat& format, const std::string& source) {
  if (s.depth.empty()) throw FileError(source + ": no data rows");
  for (auto& z : s.depth) z += format.depth_offset;
  for (auto& f : s.force) f *= format.force_sign;
  return s;
}

}  // namespace

const std::vector<std::string>& depth_column_candidates() {
  static const std::vector<std::string> names{"depth_m", "z_p_mm", "z_p_m", "depth", "z_p",
                                              "zp", "v_zp", "z"};
  return names;
}

const std::vector<std::string>& force_column_candidates() {
  static const std::vector<std::string> names{"F_z_N", "F_N", "force_N", "F_z", "F", "force",
                                              "v_Fz", "Fz", "F_wet", "F_dry", "load"};
  return names;
}

namespace {

// The depth and force columns of a CSV, picked by name from its header (only these are kept).
ColumnPicker force_columns(const ReferenceFormat& format, const std::string& source) {
  return [&format, source](const std::vector<std::string>& names) {
    return std::vector<std::size_t>{
        pick_column(names, format.depth_column, depth_column_candidates(), "depth", source),
        pick_column(names, format.force_column, force_column_candidates(), "force", source)};
  };
}

// A table of the two columns of force_columns() as a series in SI.
Series force_series(Table t, const ReferenceFormat& format, const std::string& source) {
  const double kd = column_factor(t.names[0], format.depth_unit, Dimension::kLength, "depth", source);
  const double kf = column_factor(t.names[1], format.force_unit, Dimension::kForce, "force", source);
  Series s;
  s.label = std::filesystem::path(source).filename().string();
  s.depth = std::move(t.columns[0]);
  s.force = std::move(t.columns[1]);
  for (auto& z : s.depth) z *= kd;
  for (auto& f : s.force) f *= kf;
  return finish(std::move(s), format, source);
}

// fix ave/time output, one line at a time from next(line) (false at the end); line_number()
// is the number of the line last returned.
template <class Lines>
Series ave_time_series(Lines& lines, const std::string& source, const ReferenceFormat& format) {
  std::string line;
  std::vector<std::string> names;
  std::size_t jd = 0, jf = 0;
  double kd = 1.0, kf = 1.0;
  Series s;
  s.label = std::filesystem::path(source).filename().string();
  std::vector<double> values;
  while (lines.next(line)) {
    const std::size_t number = lines.line_number();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      std::istringstream h(line.substr(first + 1));
      std::vector<std::string> fields;
      for (std::string f; h >> f;) fields.push_back(f);
      if (!fields.empty() && fields.front() == "TimeStep") {
        names = fields;
        jd = pick_column(names, format.depth_column, {"v_zp", "zp", "v_z_p"}, "depth", source);
        jf = pick_column(names, format.force_column, {"v_Fz", "Fz", "f_cone[3]"}, "force", source);
        // LIGGGHTS runs in `units si`: metres and newtons unless told otherwise.
        if (!format.depth_unit.empty()) kd = unit_factor(format.depth_unit, Dimension::kLength, "depth unit");
        if (!format.force_unit.empty()) kf = unit_factor(format.force_unit, Dimension::kForce, "force unit");
        auto& log = InputUnitLog::instance();
        log.record({"depth column", format.depth_unit.empty() ? "fix ave/time of " + source + " (units si)" : "depth_unit",
                    names[jd], format.depth_unit.empty() ? "m" : format.depth_unit, kd, "m"});
        log.record({"force column", format.force_unit.empty() ? "fix ave/time of " + source + " (units si)" : "force_unit",
                    names[jf], format.force_unit.empty() ? "N" : format.force_unit, kf, "N"});
      }
      continue;
    }
    if (names.empty())
      throw FileError(source + ":" + std::to_string(number) +
                      ": data before the '# TimeStep ...' column header of fix ave/time output");
    std::istringstream row(line);
    values.clear();
    for (std::string tok; row >> tok;) {
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(tok, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != tok.size())
        throw FileError(source + ":" + std::to_string(number) + ": '" + tok + "' is not a number");
      if (!std::isfinite(v))
        throw FileError(source + ":" + std::to_string(number) + ": non-finite value '" + tok + "'");
      values.push_back(v);
    }
    if (values.size() != names.size())
      throw FileError(source + ":" + std::to_string(number) + ": " + std::to_string(values.size()) +
                      " values, the header '# " + join(names) + "' has " +
                      std::to_string(names.size()));
    s.depth.push_back(values[jd] * kd);
    s.force.push_back(values[jf] * kf);
  }
  if (names.empty())
    throw FileError(source + ": no '# TimeStep ...' header: not fix ave/time output");
  return finish(std::move(s), format, source);
}

}  // namespace

Series parse_force_csv(const std::string& text, const std::string& source,
                       const ReferenceFormat& format) {
  return force_series(parse_csv(text, source, force_columns(format, source)), format, source);
}

Series read_force_csv(const std::filesystem::path& path, const ReferenceFormat& format) {
  const std::string source = path.string();
  return force_series(read_csv(path, force_columns(format, source)), format, source);
}

Series parse_liggghts_ave_time(const std::string& text, const std::string& source,
                               const ReferenceFormat& format) {
  TextLines lines(text);
  return ave_time_series(lines, source, format);
}

Series read_liggghts_ave_time(const std::filesystem::path& path, const ReferenceFormat& format) {
  LineReader lines(path, kMaxDataInputBytes, "reference file");
  return ave_time_series(lines, path.string(), format);
}

Series read_reference(const std::filesystem::path& path, const ReferenceFormat& format) {
  // The leading comment lines tell fix ave/time output ("# TimeStep ...") from a CSV.
  LineReader in(path, kMaxDataInputBytes, "reference file");
  for (std::string line; in.next(line);) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos) continue;
    if (line[first] != '#') break;
    if (line.find("TimeStep") != std::string::npos) return read_liggghts_ave_time(path, format);
  }
  return read_force_csv(path, format);
}

}  // namespace granpen::compare
