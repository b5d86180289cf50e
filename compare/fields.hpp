#pragma once
// The DEM fields beside the slip-line field for the same cone (issue 5 section 5; the paper's
// Fig. 6 as numbers): the snapshot is coarse-grained (compare/coarse_grain.hpp) on the nodes of
// the slip-line net built for the same cone, phi, mu_og, unit weight rho_g psi g and virtual
// pressure P = f(Theta) rho_g psi g z_p (Iikawa & Katsuragi 2024, section 3.2 and appendix),
// and on a regular r-z grid; where they agree is reported: the plastic zone's extent on the
// free surface, the stagnant zone under blunt cones and the stress on the cone face.
// docs/fields.md states the method and the file contents. No file IO here: the caller writes.
#include <cstddef>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/csv.hpp"
#include "dem/snapshot.hpp"

namespace granpen::compare {

/// Indicator thresholds (fractions of the cone speed U), defaults of `granpen fields`.
inline constexpr double kDefaultMovingFraction = 0.05;     // plastic: |V| > 0.05 U
// Moving with the cone: V_z > 0.5 U (the 0.5 contour of a smoothed velocity step is the step).
inline constexpr double kDefaultWithConeFraction = 0.5;

struct FieldsOptions {
  double width = 0.0;  // coarse-graining width w [m]; 0: one mean grain diameter
  // Continuum parameters; unset: from the snapshot (material) and the measured packing.
  std::optional<double> phi, wall_friction, cohesion, surcharge, unit_weight, packing_fraction;
  std::size_t n = 60;        // slip-line refinement
  std::size_t grid_n = 81;   // grid points across r
  double moving_fraction = kDefaultMovingFraction;
  double with_cone_fraction = kDefaultWithConeFraction;
  std::optional<double> surface_probe;  // depth of the row used for the surface extent [m]; default w
  std::size_t face_bins = 8;  // radial bins of the DEM cone-face traction
};

struct FieldsResult {
  std::string vtu;          // slip-line net with both fields as point data
  std::string vti;          // both fields on the regular r-z grid
  Table face;               // sigma_z along the loaded surface, slip line and DEM
  nlohmann::json report;    // inputs, agreement measures, citations
};

/// Checks the options (ranges named); throws InputError.
void validate(const FieldsOptions& o);

/// Packing fraction of the undisturbed layer: grains with centres between 20 % and 80 % of the
/// free-surface height and farther than 2 R from the axis (the whole box if that leaves less
/// than half of it).
double bulk_packing_fraction(const dem::Snapshot& s);

/// Builds the slip-line field, coarse-grains the snapshot and compares. Throws InputError for
/// a snapshot without a cone or above the surface, ComputeError if the net cannot be built.
FieldsResult side_by_side(const dem::Snapshot& s, const FieldsOptions& o);

}  // namespace granpen::compare
