#pragma once
// CSV curves: written with units in the header ("depth_m,F_wet_N"), read with units taken from
// the header or given by the caller, every malformed line reported by number.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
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

/// Chooses from the header the columns to keep: indices into `names`, in the order wanted.
using ColumnPicker = std::function<std::vector<std::size_t>(const std::vector<std::string>& names)>;

/// Parses CSV text: one header line, then numeric rows; '#' lines and blank lines are skipped,
/// and so are title lines before the header (the header is the last line before the first row
/// that starts with a number). Fields are separated by commas, semicolons or tabs (the header
/// decides; with semicolons or tabs a decimal comma is read too); double quotes around a header
/// field are dropped. A UTF-8 byte-order mark and CRLF line ends are accepted. Throws FileError
/// "<source>:<line>: ..." on a short row, a non-number or a non-finite value. With `pick`,
/// only the chosen columns are kept (Table::names are theirs, in that order); every field of
/// every row is still checked.
Table parse_csv(std::string_view text, const std::string& source, const ColumnPicker& pick = {});

/// Reads a CSV file line by line (core/input_file.hpp: a regular file within
/// kMaxDataInputBytes), so memory holds only the columns kept, never the whole file.
Table read_csv(const std::filesystem::path& path, const ColumnPicker& pick = {});

/// A column header split into name and unit: "depth (mm)", "F [N]", "depth/mm", "z_p_mm".
struct HeaderField {
  std::string name;
  std::string unit;  // empty if none
};
HeaderField split_header(const std::string& field);

/// The factor to SI of a column's values: from `flag_unit` (a --force-unit flag, a study's
/// force_unit) if given, else from the unit in the column's header (split_header); nullopt if
/// neither names a unit of `dim`. A flag that contradicts a unit of `dim` in the header is
/// refused (InputError naming `flag_name`, both units and the header): the header says what
/// the numbers are.
std::optional<double> column_unit(const std::string& header, const std::string& flag_unit,
                                  Dimension dim, const std::string& flag_name);

/// The unit taken for a CSV column and where it came from.
struct ColumnUnit {
  double factor = 1.0;       // to SI
  std::string unit;          // "mm"
  bool from_option = false;  // given by `option` (else read from the header)
};

/// column_unit(), but a column with no unit in its header and none given is refused
/// (InputError "<source>: the <role> column '<header>' has no unit; write it in the header,
/// e.g. 'depth (mm)', or give <option> ..."). Records the unit (core/input_units.hpp).
ColumnUnit take_column_unit(const std::string& header, const std::string& given_unit,
                            Dimension dim, const std::string& option, const std::string& source,
                            const std::string& role);

}  // namespace granpen
