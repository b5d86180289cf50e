// `granpen invert`: phi and C' from a measured force-depth curve (the inverse of WG-MALT).
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "app/command.hpp"
#include "app/layer_options.hpp"
#include "core/citations.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/units.hpp"
#include "core/version.hpp"
#include "closedform/wg_malt_inverse.hpp"

namespace granpen::app {
namespace {

struct InvertOptions {
  LayerOptions layer;
  std::string curve;
  std::string depth_column, force_column;
  std::string depth_unit, force_unit;
  std::string weighting = "relative";
  double confidence = 0.95;
  std::string json;
};

// A column chosen by name, or the first whose name starts with one of `prefixes`.
std::size_t pick_column(const std::vector<std::string>& names, const std::string& name,
                        std::initializer_list<const char*> prefixes, const char* what) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (!name.empty()) {
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j] == name) return j;
    throw InputError("--" + std::string(what) + "-column: column '" + name +
                     "' not found; the table has: " + list);
  }
  for (const char* p : prefixes)
    for (std::size_t j = 0; j < names.size(); ++j)
      if (names[j].rfind(p, 0) == 0) return j;
  throw InputError(std::string("no ") + what + " column found among: " + list + "; name it with --" +
                   what + "-column");
}

// Unit of a column: the flag if given (it may not contradict the header), else from the
// header ("depth_mm", "F [N]"), else SI.
double column_factor(const std::string& header, const std::string& flag_unit, Dimension dim,
                     const char* what) {
  const std::string flag = std::string("--") + what + "-unit";
  if (auto f = column_unit(header, flag_unit, dim, flag)) return *f;
  const HeaderField h = split_header(header);
  if (h.unit.empty()) return 1.0;  // no unit in the header: SI
  std::string units;
  for (auto u : accepted_units(dim))
    if (!u.empty()) units += (units.empty() ? "" : ", ") + std::string(u);
  throw InputError("column '" + header + "': unknown " + std::string(dimension_name(dim)) +
                   " unit '" + h.unit + "' (use " + units + ", or give " + flag + ")");
}

int run(const InvertOptions& o) {
  OutputSet outputs;
  outputs.input(o.curve, "curve");
  outputs.input(o.layer.material, "--material");
  outputs.declare(o.json, "--json");
  // Streamed: only the depth and the force column are kept (a 10^6-row file costs two columns).
  Table t = read_csv(o.curve, [&o](const std::vector<std::string>& names) {
    return std::vector<std::size_t>{
        pick_column(names, o.depth_column, {"depth", "z_p", "z"}, "depth"),
        pick_column(names, o.force_column, {"F_z", "force", "F_wet", "F"}, "force")};
  });
  const double fz = column_factor(t.names[0], o.depth_unit, Dimension::kLength, "depth");
  const double ff = column_factor(t.names[1], o.force_unit, Dimension::kForce, "force");
  std::vector<double> depth = std::move(t.columns[0]), force = std::move(t.columns[1]);
  for (auto& z : depth) z *= fz;
  for (auto& f : force) f *= ff;

  const Material m = o.layer.resolve_material();
  const wgmalt::Cone cone = o.layer.cone();
  const wgmalt::Layer layer = o.layer.layer(m, false);
  wgmalt::InverseOptions opts;
  if (o.weighting == "relative") opts.weighting = wgmalt::Weighting::kRelative;
  else if (o.weighting == "uniform") opts.weighting = wgmalt::Weighting::kUniform;
  else throw InputError("--weighting = '" + o.weighting + "' must be relative or uniform");
  opts.confidence = o.confidence;
  const wgmalt::InverseResult r = wgmalt::invert(cone, layer, depth, force, opts);

  char line[256];
  std::cout << "WG-MALT inverse fit of " << o.curve << " (" << r.points << " points, columns '"
            << t.names[0] << "', '" << t.names[1] << "')\n";
  std::snprintf(line, sizeof line, "  phi = %.4f deg   %.0f%% interval [%.4f, %.4f] deg\n",
                r.phi / kDegree, 100 * o.confidence, r.phi_lo / kDegree, r.phi_hi / kDegree);
  std::cout << line;
  std::snprintf(line, sizeof line, "  C'  = %.6g Pa   %.0f%% interval [%.6g, %.6g] Pa\n",
                r.cohesion, 100 * o.confidence, r.cohesion_lo, r.cohesion_hi);
  std::cout << line;
  std::snprintf(line, sizeof line,
                "  K_phi = %.6f  K_c = %.6f  f(Theta) = %.6f  rms residual %.4g (%s), %.4g N\n",
                r.coefficients.K_phi, r.coefficients.K_c, r.coefficients.f_theta, r.rms_residual,
                o.weighting == "relative" ? "relative" : "N", r.rms_residual_N);
  std::cout << line;

  if (!o.json.empty()) {
    nlohmann::json j;
    j["granpen"] = "invert";
    j["version"] = kVersion;
    j["curve"] = o.curve;
    j["inputs"] = {{"half_angle_deg", cone.half_angle / kDegree}, {"radius_m", cone.radius},
                   {"density_kg_m3", layer.density}, {"packing_fraction", layer.packing_fraction},
                   {"gravity_m_s2", layer.gravity}, {"weighting", o.weighting},
                   {"confidence", o.confidence}};
    j["phi_deg"] = r.phi / kDegree;
    j["phi_deg_se"] = r.phi_se / kDegree;
    j["phi_deg_interval"] = {r.phi_lo / kDegree, r.phi_hi / kDegree};
    j["cohesion_Pa"] = r.cohesion;
    j["cohesion_Pa_se"] = r.cohesion_se;
    j["cohesion_Pa_interval"] = {r.cohesion_lo, r.cohesion_hi};
    j["residual"] = {{"rms_weighted", r.rms_residual}, {"rms_N", r.rms_residual_N},
                     {"points", r.points}, {"dof", r.dof}};
    j["K_phi"] = r.coefficients.K_phi;
    j["K_c"] = r.coefficients.K_c;
    j["f_theta"] = r.coefficients.f_theta;
    j["citations"] = citations_json({"iikawa2024", "kang2018"});
    outputs.write(o.json, j.dump(2) + "\n");
    std::cout << "  summary written to " << o.json << "\n";
  }
  outputs.commit();
  return kExitOk;
}

const Registration reg{"invert", 20, [](CLI::App& parent) -> Runner {
  auto* sub = parent.add_subcommand(
      "invert", "fit the friction angle phi and cohesion C' to a measured force-depth curve");
  auto o = std::make_shared<InvertOptions>();
  sub->add_option("curve", o->curve, "CSV file with a depth and a force column")->required();
  o->layer.add_to(sub, false);
  sub->add_option("--depth-column", o->depth_column, "name of the depth column (default: first named depth*, z_p*)");
  sub->add_option("--force-column", o->force_column, "name of the force column (default: first named F_z*, force*, F*)");
  sub->add_option("--depth-unit", o->depth_unit, "unit of the depth column if the header has none (m, mm, ...); refused if it contradicts the header");
  sub->add_option("--force-unit", o->force_unit, "unit of the force column if the header has none (N, mN, kN); refused if it contradicts the header");
  sub->add_option("--weighting", o->weighting, "relative (constant relative noise, default) or uniform");
  sub->add_option("--confidence", o->confidence, "confidence level of the intervals (default 0.95)");
  sub->add_option("--json", o->json, "write phi_deg, cohesion_Pa, their intervals and the residual as JSON (- for standard output)");
  return [o] { return run(*o); };
}};

}  // namespace
}  // namespace granpen::app
