#pragma once
// CSV curves: written with units in the header ("depth_m,F_wet_N"), read with units taken from
// the header or given by the caller, every malformed line reported by number.
#include <filesystem>
#include <string>
#include <vector>

#include "core/units.hpp"

namespace granpen {

/// A table of named numeric columns, all of the same length.
struct Table {
  std::vector<std::string> names;             // header fields as written, e.g. "depth_m"
  std::vector<std::vector<double>> columns;   // columns[j][i]: row i of column j

  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  /// Index of the column called `name`, or throws InputError listing the names.
  [[nodiscard]] std::size_t index(const std::string& name) const;
};

/// Formats a table as CSV (full double precision, "%.10g"), header first.
std::string to_csv(const Table& table);

/// Writes `table` to `path` atomically.
void write_csv(const std::filesystem::path& path, const Table& table);

/// Parses CSV text: one header line, then numeric rows; '#' lines and blank lines are skipped.
/// Throws FileError "<source>:<line>: ..." on a short row, a non-number or a non-finite value.
Table parse_csv(const std::string& text, const std::string& source);

/// Reads and parses a CSV file.
Table read_csv(const std::filesystem::path& path);

/// A column header "name_unit" (e.g. "depth_mm", "force_N") or "name [unit]" split into parts.
struct HeaderField {
  std::string name;
  std::string unit;  // empty if none
};
HeaderField split_header(const std::string& field);

}  // namespace granpen
