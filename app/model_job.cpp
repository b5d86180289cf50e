#include "app/model_job.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/citations.hpp"
#include "core/input_units.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "core/version.hpp"

namespace granpen::app {

namespace {

// Each input is finite and in range on its own, but products such as rho_g g z_p R_p^2 can still
// overflow a double (1e308 kg/m3, 1e308 m/s2): refuse, naming the inputs, instead of writing inf.
void require_finite_curve(const ModelJob& job, const Table& table) {
  for (std::size_t j = 0; j < table.columns.size(); ++j)
    for (const double v : table.columns[j])
      if (!std::isfinite(v))
        throw InputError(table.names[j] + " = " + format_number(v) +
                         " overflows: the inputs are out of any physical scale (R = " +
                         format_number(job.cone.radius) + " m, rho_g = " +
                         format_number(job.layer.density) + " kg/m3, g = " +
                         format_number(job.layer.gravity) + " m/s2, C' = " +
                         format_number(job.layer.cohesion) + " Pa)");
}

}  // namespace

void run_model_job(const ModelJob& job, std::ostream& out, OutputSet& outputs) {
  if (!std::isfinite(job.depth_max) || !std::isfinite(wgmalt::burial_depth(job.cone)))
    throw InputError("radius R = " + format_number(job.cone.radius) +
                     " m is too large: the burial depth R / tan(Theta) overflows");
  const wgmalt::Coefficients k = wgmalt::coefficients(job.cone, job.layer);

  Table table;
  table.names = {"depth_m", "R_p_m", "V_p_m3", "S_p_m2", "F_dry_N", "F_C_N", "F_wet_N"};
  table.columns.assign(table.names.size(), {});
  for (std::size_t i = 0; i < job.points; ++i) {
    const double z = job.depth_max * static_cast<double>(i + 1) / static_cast<double>(job.points);
    const wgmalt::Penetration p = wgmalt::penetration(job.cone, z);
    const wgmalt::Forces f = wgmalt::forces(k, job.layer, p);
    for (std::size_t j = 0; const double v : {z, p.R_p, p.V_p, p.S_p, f.F_dry, f.F_C, f.F_wet})
      table.columns[j++].push_back(v);
  }
  require_finite_curve(job, table);

  char line[256];
  out << "WG-MALT (Iikawa & Katsuragi 2024, Eqs. 10-13), material " << job.material.name << "\n";
  std::snprintf(line, sizeof line,
                "  phi = %.4g deg, psi = %.4g, rho_g = %.6g kg/m3, C' = %.6g Pa, g = %.6g m/s2\n"
                "  cone: Theta = %.4g deg, R = %.6g mm (buried at z_p = %.6g mm)\n",
                job.layer.friction_angle / kDegree, job.layer.packing_fraction, job.layer.density,
                job.layer.cohesion, job.layer.gravity, job.cone.half_angle / kDegree,
                job.cone.radius * 1e3, wgmalt::burial_depth(job.cone) * 1e3);
  out << line;
  std::snprintf(line, sizeof line,
                "  K_phi = %.6f   K_c = %.6f   beta = %.4f deg   f(Theta) = %.6f\n", k.K_phi,
                k.K_c, k.beta / kDegree, k.f_theta);
  out << line;
  out << "   depth [mm]     F_dry [N]       F_C [N]     F_wet [N]\n";
  const std::size_t stride = std::max<std::size_t>(1, job.points / std::max<std::size_t>(1, job.printed_rows));
  for (std::size_t i = stride - 1; i < job.points; i += stride) {
    std::snprintf(line, sizeof line, "  %11.4f  %12.6g  %12.6g  %12.6g\n", table.columns[0][i] * 1e3,
                  table.columns[4][i], table.columns[5][i], table.columns[6][i]);
    out << line;
  }

  // Staged: the caller renames every file into place once the whole command has succeeded.
  if (job.csv_path) {
    outputs.write(*job.csv_path, to_csv(table));
    out << "  curve written to " << job.csv_path->string() << "\n";
  }
  if (job.json_path) {
    nlohmann::json j;
    j["granpen"] = "model";
    j["version"] = kVersion;
    j["material"] = {{"name", job.material.name}, {"source", job.material.source}};
    j["inputs"] = {{"friction_angle_deg", job.layer.friction_angle / kDegree},
                   {"packing_fraction", job.layer.packing_fraction},
                   {"density_kg_m3", job.layer.density},
                   {"cohesion_Pa", job.layer.cohesion},
                   {"gravity_m_s2", job.layer.gravity},
                   {"half_angle_deg", job.cone.half_angle / kDegree},
                   {"radius_m", job.cone.radius},
                   {"depth_max_m", job.depth_max},
                   {"points", job.points}};
    j["K_phi"] = k.K_phi;
    j["K_c"] = k.K_c;
    j["beta_deg"] = k.beta / kDegree;
    j["f_theta"] = k.f_theta;
    j["burial_depth_m"] = wgmalt::burial_depth(job.cone);
    j["F_wet_at_depth_max_N"] = table.columns[6].back();
    j["K_phi_note"] = "K_phi from the reconstructed A(eta, phi) by converged quadrature "
                      "(docs/theory/wg-malt.md), not the printed value";
    j["input_units"] = input_units_json();
    j["citations"] = citations_json({"iikawa2024", "kang2018", "reissner1924"});
    outputs.write(*job.json_path, j.dump(2) + "\n");
    out << "  summary written to " << job.json_path->string() << "\n";
  }
}

}  // namespace granpen::app
