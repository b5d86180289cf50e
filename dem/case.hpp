#pragma once
// A DEM case file: which material, which contact sub-models, the box, the layer, the packing
// protocol, the cone and the run controls. Every key is a declared ParamSpec (unit, range,
// default, help); unknown keys are rejected. docs/dem-case.md describes every key.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/material.hpp"
#include "core/schema.hpp"

namespace granpen::dem {

/// Rolling-resistance sub-model.
enum class RollingModel { kNone, kJiang, kEpsd3, kCdt };
/// Twisting-resistance sub-model.
enum class TwistingModel { kNone, kJiang };

std::string_view to_string(RollingModel m);
std::string_view to_string(TwistingModel m);

/// Contact parameters actually used (material values after the case's overrides).
struct ContactSpec {
  double youngs_modulus = 0.0;   // E [Pa], particles, floor and cone
  double poisson_ratio = 0.0;    // nu
  double restitution = 0.0;      // e, all pairs
  double friction_pp = 0.0;      // mu_gg, particle-particle
  double friction_floor = 0.0;   // particle-floor (default mu_gg: floor of particle material)
  double friction_cone = 0.0;    // mu_og, particle-cone
  double chi = 0.0;              // shape parameter of Eq. (5)
  RollingModel rolling = RollingModel::kJiang;
  TwistingModel twisting = TwistingModel::kJiang;
  double epsd3_mu_r = 0.0;       // epsd3 and cdt rolling coefficient mu_r (default 0.525 chi)
  double epsd3_stiffness = 1.0;  // epsd3 rollingStiffness factor
  double epsd3_damping = 0.0;    // epsd3 rolling viscous damping eta_r
  double cohesion = 0.0;         // C [Pa] of Eq. (6)
  double bond_range = 0.1;       // Delta x of Eq. (6), fraction of the pair's mean diameter
};

struct ParticleSpec {
  std::vector<double> diameters;  // [m], after the diameter scale factor
  std::vector<double> mix_ratio;  // by number
  double density = 0.0;           // [kg/m^3]
  double diameter_scale = 1.0;
  [[nodiscard]] double mean_diameter() const;  // number-weighted
  [[nodiscard]] double max_diameter() const;
  [[nodiscard]] double min_diameter() const;
};

struct BoxSpec {
  double width_x = 0.0;       // periodic [m]
  double width_y = 0.0;       // periodic [m]
  double height = 0.0;        // top of the insertion region [m]
  double layer_height = 0.0;  // particles with centre above are removed [m]
};

struct PackSpec {
  std::uint64_t seed = 1;
  double insert_fraction = 0.0;   // solid fraction of the random insertion cloud
  double friction = 0.30;         // mu during packing (paper: 0.30)
  double chi = 0.0;               // chi during packing (paper: 0)
  double rest_velocity = 0.0;     // rms speed below which the bed is at rest [m/s]
  double min_relax_time = 0.0;    // relaxation after the switch and after the trim [s]
  double max_time = 0.0;          // give up settling after this simulated time [s]
  double target_fraction = 0.0;   // packing fraction used to size the insertion
};

struct ConeSpec {
  double half_angle = 0.0;     // Theta [rad]
  double radius = 0.0;         // R [m]
  double speed = 0.0;          // downward [m/s]
  double friction = 0.0;       // mu_og (copy of ContactSpec::friction_cone)
  double shaft_length = 0.0;   // cylinder above the rim [m]; 0: flat top at the rim
  double gap = 0.0;            // initial tip height above the free surface [m]
  std::optional<double> stop_depth;  // depth of the tip below the free surface [m]; default R/tan(Theta)
  double relax_time = 0.0;     // relaxation of the imported layer before the cone moves [s]
  [[nodiscard]] double height() const;  // R / tan(Theta)
  [[nodiscard]] double final_depth() const;
};

struct ReposeSpec {
  double disk_radius = 0.0;    // [m]
  double pour_height = 0.0;    // top of the pouring column [m]
  double pour_radius = 0.0;    // radius of the pouring column [m]
  std::int64_t particles = 0;
  // Set: a low column (2 d_max tall) whose bottom is this far above the top of the resting
  // pile, raised as the pile grows; unset: the fixed column pour_height/2..pour_height [m]
  std::optional<double> drop_height;
};

struct RunSpec {
  double timestep = 0.0;          // [s]
  double rayleigh_fraction = 0.0; // dt / T_R actually used (computed)
  double gravity = 0.0;           // [m/s^2], along -z
  double skin = 0.0;              // neighbour-list skin [m]
  double force_interval = 0.0;    // depth between force rows [m]
  double vtk_interval = 0.0;      // simulated time between particle files [s]; 0: none
  double checkpoint_interval = 0.0;  // simulated time between checkpoints [s]; 0: none
  double max_overlap = 0.0;       // divergence bound, fraction of the smaller radius
};

struct DemCase {
  std::string name;
  std::filesystem::path source;   // the case file
  Material material;              // as loaded (before overrides)
  ContactSpec contact;
  ParticleSpec particles;
  BoxSpec box;
  PackSpec pack;
  ConeSpec cone;
  ReposeSpec repose;
  RunSpec run;
  std::vector<std::string> warnings;  // e.g. dt outside 0.2-0.4 T_R
};

/// The declared keys of each section ("" is the top level), for --help and docs.
const std::vector<std::pair<std::string, std::vector<ParamSpec>>>& case_schema();

/// Parses a case from TOML text; `source` names it in messages, `base_dir` resolves a
/// material file path.
DemCase parse_case(std::string_view text, const std::string& source,
                   const std::filesystem::path& base_dir);
/// Reads a case file.
DemCase load_case(const std::filesystem::path& path);

/// Rayleigh time T_R = pi d sqrt(2(1+nu) rho / E) / (2 (0.1631 nu + 0.8766)) for diameter d.
/// Otsubo et al. (2017); as quoted in section 2.2 of Iikawa & Katsuragi (2024).
double rayleigh_time(double diameter, double density, double youngs, double poisson);

/// Otsubo et al. (2017): recommended dt range as fractions of T_R.
inline constexpr double kRayleighFractionLo = 0.2;
inline constexpr double kRayleighFractionHi = 0.4;

}  // namespace granpen::dem
