#pragma once
// One function per fuzz target: parse one input the way granpen does. The libFuzzer entry
// points (fuzz/*_fuzz.cpp) and the regression tests (tests/regression/fuzz_replay_test.cpp,
// which replay fuzz/corpus/ and fuzz/crashes/) call the same code. Each returns normally on
// success or on a granpen error (InputError, FileError, ComputeError); anything else escaping
// is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/material.hpp"
#include "core/schema.hpp"
#include "core/toml_reader.hpp"
#include "fuzz/fuzz_common.hpp"

namespace granpen::fuzz {

/// Generic case-file reading as the slip-line field command does it (`granpen field --case`,
/// app/cmd_field.cpp): the optional [field] section, unknown-key check, quantities of every
/// dimension, strings, integers, booleans, quantity lists.
inline void toml_reader_one(const std::string& text) {
  expect_granpen_errors_only([&] {
    const TomlReader file = TomlReader::from_string(text, "fuzz.toml");
    const TomlReader t = file.has("field") ? file.section("field") : file;
    static const std::vector<ParamSpec> specs = {
        {"phi", "friction angle phi", Dimension::kAngle, "deg", Range::closed_open(0.0, 1.5), std::nullopt, ""},
        {"cohesion", "cohesion c", Dimension::kPressure, "Pa", Range::non_negative(), 0.0, ""},
        {"radius", "radius a", Dimension::kLength, "mm", Range::open_closed(0.0, 10.0), std::nullopt, ""},
        {"unit_weight", "unit weight", Dimension::kUnitWeight, "N/m^3", Range::non_negative(), 0.0, ""},
        {"speed", "speed", Dimension::kVelocity, "mm/s", Range::open_closed(0.0, 100.0), 1.0, ""},
        {"time", "time", Dimension::kTime, "s", Range::non_negative(), 0.0, ""},
        {"n", "count n", Dimension::kDimensionless, "", Range::closed(2.0, 1e6), 10.0, ""}};
    for (const auto& s : specs) (void)t.optional_quantity(s);
    for (const auto& s : specs)
      if (t.has(s.key)) (void)t.quantity_list(s);
    (void)t.optional_string("geometry");
    if (t.has("n")) (void)t.table()["n"].value<long long>();
    (void)t.table()["convergence"].value_or(false);
    for (const auto& [key, node] : t.table())
      if (node.is_table()) (void)t.section(key.str()).optional_string("name");
    t.require_known_keys({"phi", "cohesion", "radius", "unit_weight", "speed", "time", "n",
                          "geometry", "convergence"});
  });
}

inline void material_one(const std::string& text) {
  expect_granpen_errors_only([&] { (void)parse_material(text, "fuzz-material.toml"); });
}

inline void csv_one(const std::string& text) {
  expect_granpen_errors_only([&] {
    const Table t = parse_csv(text, "fuzz.csv");
    for (const auto& name : t.names) (void)split_header(name);
    (void)to_csv(t);
  });
}

/// A scratch file of this process for the parsers that read a path (dump, checkpoint).
inline std::filesystem::path scratch_file(const std::string& stem) {
  const auto dir = std::filesystem::temp_directory_path();
  return dir / ("granpen_fuzz_" + stem + "_" + std::to_string(::getpid()));
}

inline void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(),
                                                             static_cast<std::streamsize>(bytes.size()));
}

}  // namespace granpen::fuzz
