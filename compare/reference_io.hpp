#pragma once
// Reference forces from outside granpen's DEM: the CSV files of the shared LIGGGHTS benchmark
// (`z_p_mm,F_z_N,...`), granpen's own `force_depth.csv` (`depth_m,F_z_N,...`), any CSV with a
// depth and a force column (units in the header: `depth_mm`, `F [N]`), and the raw output of
// LIGGGHTS `fix ave/time` (`# TimeStep v_ztip v_zp v_Fx v_Fy v_Fz`, SI). Every malformed line is
// reported as "<file>:<line>: ...".
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compare/series.hpp"

namespace granpen::compare {

/// How to read a reference file. Empty column names: found by name (see reference_io.cpp).
struct ReferenceFormat {
  std::string depth_column;   // e.g. "z_p_mm"; its unit from the header unless depth_unit is set
  std::string force_column;   // e.g. "F_z_N"
  std::string depth_unit;     // overrides the header's unit ("mm")
  std::string force_unit;     // overrides the header's unit ("N")
  double force_sign = 1.0;    // -1 if the file stores the force on the layer (downward positive)
  double depth_offset = 0.0;  // [m] added to every depth (e.g. a free surface measured otherwise)
};

/// The depth and force column names tried, in order, when none is given.
const std::vector<std::string>& depth_column_candidates();
const std::vector<std::string>& force_column_candidates();

/// Reads a CSV of depth and force. Throws FileError "<file>:<line>: ..." on malformed rows,
/// InputError naming the file on a missing column or unknown unit.
Series read_force_csv(const std::filesystem::path& path, const ReferenceFormat& format = {});
/// The same from text (`source` names it in messages).
Series parse_force_csv(const std::string& text, const std::string& source,
                       const ReferenceFormat& format = {});

/// Reads raw LIGGGHTS/LAMMPS `fix ave/time` output whose column header line is
/// "# TimeStep <names...>"; depth from v_zp (or the given column), force from v_Fz. SI units.
Series read_liggghts_ave_time(const std::filesystem::path& path, const ReferenceFormat& format = {});
Series parse_liggghts_ave_time(const std::string& text, const std::string& source,
                               const ReferenceFormat& format = {});

/// Either of the above, chosen by content: a "# TimeStep" header line means ave/time output.
Series read_reference(const std::filesystem::path& path, const ReferenceFormat& format = {});

}  // namespace granpen::compare
