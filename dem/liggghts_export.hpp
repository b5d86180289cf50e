#pragma once
// A DEM case as a LIGGGHTS input deck (`granpen dem export-liggghts CASE.toml DIR`): the same
// box, grains, materials, packing protocol, cone and force output, with the closest LIGGGHTS
// sub-models (hertz, tangential history, rolling_friction epsd3), so that the paper's full-scale
// cases can run on a distributed engine (`mpirun -np N liggghts -in in.granpen`) and be
// imported by the harness (compare/reference_io reads the deck's `fix ave/time` force file).
// The differences to granpen's own engine are listed in the deck's header (`notes`).
// Pure functions: text in, text out; the command writes the files.
#include <cstddef>
#include <string>
#include <vector>

#include "dem/case.hpp"

namespace granpen::dem {

struct LiggghtsExportOptions {
  std::size_t cone_segments = 64;  // facets around the cone axis in the STL
  bool drop_cohesion = false;      // export a wet case (C > 0) as its dry run
};

struct LiggghtsDeck {
  std::string input;                 // in.granpen
  std::string cone_stl;              // cone.stl (ASCII)
  std::vector<std::string> notes;    // the differences to granpen's engine (also in the header)
  std::size_t inserted = 0;          // grains inserted by the deck
  long long penetration_steps = 0;   // steps of the cone stage
  long long force_every = 0;         // steps averaged into one force row
};

/// File names inside the export folder.
inline constexpr const char* kLiggghtsInput = "in.granpen";
inline constexpr const char* kLiggghtsConeStl = "cone.stl";
inline constexpr const char* kLiggghtsForceFile = "force_depth.txt";

/// The epsd3 parameters closest to Jiang's rolling model of Eq. (5) for chi:
/// mu_r = 0.525 chi (the same limit torque 0.525 chi r* |F_n|) and the stiffness factor
/// k_r / (k_n mu_r^2 r*^2) = 0.25 / 0.525^2 = 0.907 of Jiang's spring 0.25 (chi r*)^2 k_n,
/// raised to LIGGGHTS' lower bound 1 (`jiang_stiffness_factor` returns the unraised value).
double jiang_stiffness_factor();
inline constexpr double kLiggghtsMinRollingStiffness = 1.0;

/// ASCII STL of the cone: tip at the origin pointing down (-z), half-angle Theta, base radius
/// R at z = R / tan(Theta), a cylinder of `shaft_length` above it, closed by a flat cap;
/// outward normals. Throws InputError for segments outside [8, 4096].
std::string cone_stl(const ConeSpec& cone, std::size_t segments);

/// The complete deck. Throws InputError for C > 0 unless drop_cohesion (LIGGGHTS has no
/// Eq. (6) bond) and for a cone that does not fit below the top of the box.
LiggghtsDeck liggghts_deck(const DemCase& c, const LiggghtsExportOptions& options = {});

}  // namespace granpen::dem
