#pragma once
// A study: the cases of a comparison (material, cone, C values) and where each case's reference
// forces come from: a DEM case file run (or reused) by the harness, or external force files
// (LIGGGHTS output, any CSV of depth and force). Format: docs/harness.md.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compare/reference_io.hpp"
#include "compare/series.hpp"
#include "core/material.hpp"
#include "core/schema.hpp"
#include "closedform/wg_malt.hpp"

#include "core/output.hpp"

namespace granpen::compare {

/// How a report judges a comparison (docs/harness.md, "Verdicts"). A ratio agrees when its
/// whole spread lies within `ratio_tolerance` of 1, disagrees when its whole spread lies
/// outside, and is inconclusive otherwise; an exponent likewise within `exponent_tolerance` of
/// the model's. A DEM reference whose cone radius is fewer than `min_scale` grain diameters is
/// not taken as a continuum: its comparisons are inconclusive whatever their values.
struct VerdictPolicy {
  double ratio_tolerance = 0.25;
  double exponent_tolerance = 0.3;
  // The smallest R/d of the paper's DEM runs (R = 28.6-42.9 mm, d = 2 mm: 14-21), section 2.3
  // of Iikawa & Katsuragi (2024).
  double min_scale = 14.0;
  // The continuum window: the rows where the cone's section at the free surface has a radius
  // R_p of at least this many grain diameters (the face then touches many grains).
  double continuum_radius = 5.0;
};

struct StudyCase {
  std::string name;
  Material material;
  wgmalt::Cone cone;
  std::vector<double> cohesion;     // C [Pa]; the first is 0 (the dry run F_C is taken against)
  std::optional<std::filesystem::path> dem_case;  // DEM case file; cone and C set by the study
  std::vector<std::filesystem::path> references;  // one force file per C (instead of dem_case)
  ReferenceFormat format;
  double wall_friction = 0.0;       // tan(delta) on the cone face for the slip-line net
  std::optional<double> stop_depth; // DEM stop depth [m]; default: full burial
  std::optional<double> packing_fraction;  // psi of the model; default: the material's
  std::optional<double> grain_diameter;    // mean grain diameter of reference files [m]
  // DEM cases: one independently packed layer per seed (empty: the DEM case's own seed). The
  // ratios of the verdicts are then averaged over the layers, with their spread between them.
  std::vector<std::uint64_t> seeds;
};

struct Study {
  std::string name;
  std::string title;
  std::filesystem::path source;
  std::string source_text;          // the study file as read (copied into the report)
  double window_fraction = kPaperWindowFraction;
  std::size_t slipline_n = 0;       // refinement of the slip-line nets
  VerdictPolicy verdict;
  std::vector<StudyCase> cases;
};

/// The declared keys of `[study]` and of each `[cases.NAME]` table.
const std::vector<ParamSpec>& study_schema();
const std::vector<ParamSpec>& case_schema();

/// Parses a study; relative paths are resolved against `base_dir`. Throws InputError naming
/// the file, the case and the key.
Study parse_study(const std::string& text, const std::string& source,
                  const std::filesystem::path& base_dir);
Study load_study(const std::filesystem::path& path);

/// Refuses a study whose DEM case file or reference force files are missing (FileError naming
/// the file and its case). Commands call it before they create any output.
void check_study_files(const Study& study);

/// Records the study file and the files it names as inputs of `outputs` (no output may
/// replace one of them).
void add_study_inputs(const Study& study, OutputSet& outputs);

}  // namespace granpen::compare
