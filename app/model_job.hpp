#pragma once
// The WG-MALT curve job shared by `granpen model` and the default `granpen run`:
// coefficients, a force-depth table (printed and written as CSV) and a JSON summary.
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "core/material.hpp"
#include "core/output.hpp"
#include "closedform/wg_malt.hpp"

namespace granpen::app {

struct ModelJob {
  Material material;
  wgmalt::Cone cone;
  wgmalt::Layer layer;            // friction angle, density, packing, cohesion, gravity
  double depth_max = 0.0;         // [m]
  std::size_t points = 0;         // rows of the curve
  std::size_t printed_rows = 0;   // rows of the short table on the terminal
  std::optional<std::filesystem::path> csv_path;
  std::optional<std::filesystem::path> json_path;
};

/// Computes the curve, prints the coefficients and a short table to `out`, stages the files
/// in `outputs` (written when the caller commits them).
void run_model_job(const ModelJob& job, std::ostream& out, OutputSet& outputs);

}  // namespace granpen::app
