#pragma once
// A granular material: the continuum parameters used by the closed form and the slip-line
// solver, and the DEM contact parameters of Table 1 of Iikawa & Katsuragi (2024).
#include <filesystem>
#include <string>
#include <vector>

#include "core/schema.hpp"

namespace granpen {

struct Material {
  std::string name;
  std::string description;
  std::string source;             // file it came from, or "built-in:<name>"

  // Continuum model.
  double friction_angle = 0.0;    // phi [rad], angle of repose used as internal friction angle
  double packing_fraction = 0.0;  // psi [-]
  double density = 0.0;           // rho_g [kg/m^3], grain density

  // DEM contact model (Eqs. 2-6 of the paper).
  double youngs_modulus = 0.0;    // E [Pa]
  double poisson_ratio = 0.0;     // nu [-]
  double friction_pp = 0.0;       // mu_gg
  double friction_pw = 0.0;       // mu_og (intruder-particle)
  double rolling_shape_chi = 0.0; // chi of Eq. (5)
  double restitution = 0.0;       // e
  std::vector<double> diameters;  // [m]
  std::vector<double> mix_ratio;  // by number, same length as diameters
  double intruder_density = 0.0;  // [kg/m^3]
  double timestep = 0.0;          // [s]
  std::vector<double> cohesion_study;  // C values [Pa] of the paper's study
};

/// The declared keys of a material file (used for reading, --help and docs/user-guide).
const std::vector<ParamSpec>& material_schema();

/// Names of the materials built into the executable ("angular", "spherical").
std::vector<std::string> builtin_material_names();

/// Parses a material from TOML text; `source` names it in messages.
Material parse_material(std::string_view text, const std::string& source);

/// Loads "angular" / "spherical" (built in) or a TOML file path.
Material load_material(const std::string& name_or_path);

}  // namespace granpen
