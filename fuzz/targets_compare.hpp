#pragma once
// Fuzz targets of the comparison harness's inputs: study files and reference force series
// (CSV and LIGGGHTS `fix ave/time` output). See fuzz/targets.hpp.
#include <string>

#include "compare/reference_io.hpp"
#include "compare/study.hpp"
#include "fuzz/targets.hpp"

namespace granpen::fuzz {

inline void study_one(const std::string& text) {
  expect_granpen_errors_only(
      [&] { (void)compare::parse_study(text, "fuzz-study.toml", "/nonexistent-granpen-fuzz"); });
}

inline void force_csv_one(const std::string& text) {
  expect_granpen_errors_only([&] { (void)compare::parse_force_csv(text, "fuzz-force.csv"); });
  expect_granpen_errors_only([&] { (void)compare::parse_liggghts_ave_time(text, "fuzz-ave.txt"); });
}

}  // namespace granpen::fuzz
