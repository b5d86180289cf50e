#pragma once
// Fuzz targets of the DEM input files: case files (dem/case.hpp), LIGGGHTS/LAMMPS dumps
// (dem/layer.hpp) and penetration checkpoints (dem/workflow.hpp). See fuzz/targets.hpp.
#include <filesystem>
#include <string>

#include "dem/case.hpp"
#include "dem/layer.hpp"
#include "fuzz/targets.hpp"

namespace granpen::fuzz {

inline void dem_case_one(const std::string& text) {
  // base_dir: a material given as a relative path is looked up in a folder that does not exist.
  expect_granpen_errors_only(
      [&] { (void)dem::parse_case(text, "fuzz-case.toml", "/nonexistent-granpen-fuzz"); });
}

inline void dump_one(const std::string& bytes) {
  static const std::filesystem::path path = scratch_file("dump");
  write_bytes(path, bytes);
  expect_granpen_errors_only([&] {
    const dem::Layer layer = dem::read_dump(path);
    (void)dem::particles_from_layer(layer, 2500.0);
  });
}

}  // namespace granpen::fuzz
