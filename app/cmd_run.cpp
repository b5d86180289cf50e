// `granpen run`: the main job on the embedded default case.
// Today that is the WG-MALT curve of the paper's ANGULAR material for the Theta = 30 deg,
// R = 28.6 mm cone at C = 2.1 kPa (the wettest ANGULAR case of the study), printed as a table and
// written as CSV and JSON into the output folder. The comparison harness extends it.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/command.hpp"
#include "app/model_job.hpp"
#include "core/error.hpp"
#include "core/units.hpp"

namespace granpen::app {
namespace {

constexpr double kDefaultHalfAngle = 30.0 * kDegree;   // Iikawa & Katsuragi (2024), section 2.3
constexpr double kDefaultRadius = 28.6e-3;             // [m], JGS-1431 portable cone
constexpr double kDefaultCohesion = 2.1e3;             // [Pa], largest ANGULAR C of the study
constexpr std::size_t kDefaultPoints = 100;
constexpr std::size_t kPrintedRows = 10;

struct RunOptions {
  std::string out_dir = "granpen-run";
};

int run(const RunOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw FileError("cannot create output folder '" + o.out_dir + "': " + ec.message());
  ModelJob job;
  job.material = load_material("angular");
  job.cone = {kDefaultHalfAngle, kDefaultRadius};
  job.layer.friction_angle = job.material.friction_angle;
  job.layer.density = job.material.density;
  job.layer.packing_fraction = job.material.packing_fraction;
  job.layer.cohesion = kDefaultCohesion;
  job.layer.gravity = kPaperGravity;
  job.depth_max = wgmalt::burial_depth(job.cone);
  job.points = kDefaultPoints;
  job.printed_rows = kPrintedRows;
  job.csv_path = std::filesystem::path(o.out_dir) / "wg_malt_curve.csv";
  job.json_path = std::filesystem::path(o.out_dir) / "wg_malt_summary.json";
  std::cout << "granpen run: default case (ANGULAR, Theta = 30 deg, R = 28.6 mm, C = 2.1 kPa)\n";
  run_model_job(job, std::cout);
  return kExitOk;
}

const Registration reg{"run", 0, [](CLI::App& parent) -> Runner {
  auto* sub = parent.add_subcommand("run", "run the main job on the embedded default case");
  auto o = std::make_shared<RunOptions>();
  sub->add_option("--out-dir", o->out_dir, "output folder (default granpen-run)");
  return [o] { return run(*o); };
}};

}  // namespace
}  // namespace granpen::app
