// `granpen fem`: the finite-element cross-check. A rigid flat punch (strip or circle, smooth or
// rough) or a pre-embedded rigid cone (--half-angle; face smooth, rough or with wall friction
// --wall-friction) pushed by prescribed displacement into an elasto-plastic Mohr-Coulomb half-space, solved
// with PETSc (SNES Newton + line search; options under the prefix -fem_); progress per increment,
// the load-displacement CSV, a VTU of displacement, stress and plastic strain, a JSON summary.
// Runs under `mpirun -np N granpen fem ...` too: rank 0 prints and writes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <petscsys.h>

#include "app/command.hpp"
#include "app/options.hpp"
#include "core/params.hpp"
#include "core/citations.hpp"
#include "core/input_units.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/toml_reader.hpp"
#include "core/units.hpp"
#include "core/version.hpp"
#include "mesh/vtk_writer.hpp"
#include "fem/fem_punch.hpp"

namespace granpen::app {
namespace {

constexpr double kMaxPhi = 60.0 * kDegree;

const ParamSpec kE{"youngs_modulus", "Young's modulus E", Dimension::kPressure, "Pa",
                   Range::positive(), std::nullopt, "elastic modulus of the layer",
    usual::kModulus};
const ParamSpec kNu{"poisson_ratio", "Poisson ratio nu", Dimension::kDimensionless, "",
                    Range::open(-1.0, 0.5), 0.3, "Poisson ratio"};
const ParamSpec kC{"cohesion", "cohesion c", Dimension::kPressure, "Pa", Range::non_negative(),
                   0.0, "cohesion c",
    usual::kStress};
const ParamSpec kPhiSpec{"phi", "friction angle phi", Dimension::kAngle, "deg",
                         Range::closed_open(0.0, kMaxPhi), std::nullopt,
                         "internal friction angle (0: Tresca)",
    usual::kFrictionAngle};
const ParamSpec kPsi{"psi", "dilation angle psi", Dimension::kAngle, "deg",
                     Range::closed_open(0.0, kMaxPhi), std::nullopt,
                     "dilation angle (default phi: associated flow)",
    usual::kFrictionAngle};
const ParamSpec kQ{"surcharge", "surcharge q", Dimension::kPressure, "Pa", Range::non_negative(),
                   0.0, "pressure on the free surface",
    usual::kStress};
const ParamSpec kGamma{"unit_weight", "unit weight gamma", Dimension::kUnitWeight, "N/m3",
                       Range::non_negative(), 0.0, "unit weight of the layer",
    usual::kUnitWeight};
const ParamSpec kK0{"k0", "earth pressure coefficient K0", Dimension::kDimensionless, "",
                    Range::open(0.0, 5.0), std::nullopt, "in-situ K0 (default 1 - sin phi)"};
const ParamSpec kRadius{"radius", "radius a", Dimension::kLength, "m", Range::positive(),
                        std::nullopt, "punch radius, or strip half-width",
    usual::kFootingSize};
const ParamSpec kExtentR{"extent_r", "mesh extent in r", Dimension::kLength, "m",
                         Range::positive(), std::nullopt, "side boundary r = R (default 5 a)",
    usual::kFootingSize};
const ParamSpec kExtentZ{"extent_z", "mesh depth", Dimension::kLength, "m", Range::positive(),
                         std::nullopt, "bottom boundary z = -H (default 4 a)",
    usual::kFootingSize};
const ParamSpec kHEdge{"h_edge", "element size at the edge", Dimension::kLength, "m",
                       Range::positive(), std::nullopt, "element size at the punch edge (default a/25)",
    usual::kFootingSize};
const ParamSpec kHFar{"h_far", "largest element size", Dimension::kLength, "m",
                      Range::positive(), std::nullopt, "largest element size (default 0.8 a)",
    usual::kFootingSize};
const ParamSpec kGrowth{"growth", "element size growth", Dimension::kDimensionless, "",
                        Range::closed(0.0, 2.0), 0.25, "size growth per unit distance from the edge"};
const ParamSpec kHalfAngle{"half_angle", "cone half-angle Theta", Dimension::kAngle, "deg",
                           Range::closed(5.0 * kDegree, 89.0 * kDegree), std::nullopt,
                           "pre-embedded cone of this half-angle (default: flat punch)",
    usual::kConeAngle};
const ParamSpec kWallFriction{"wall_friction", "wall friction mu = tan(delta)",
                              Dimension::kDimensionless, "", Range::closed(0.0, 1.0), 0.0,
                              "Coulomb friction on the cone face (full sliding)"};
const ParamSpec kSettlement{"displacement", "final settlement", Dimension::kLength, "m",
                            Range::positive(), std::nullopt, "final punch settlement (default 0.05 a)",
    usual::kFootingSize};

struct FemOptions {
  std::string case_file, symmetry, base;
  std::optional<double> E, nu, c, phi, psi, q, gamma, k0, radius, extent_r, extent_z, h_edge,
      h_far, growth, settlement, half_angle, wall_friction;
  std::optional<long long> increments, quadrature;
  std::optional<double> plateau;
  std::string out_csv, out_vtu, json, petsc_options, description;
  bool quiet = false;
};

void merge_case(FemOptions& o) {
  if (o.case_file.empty()) return;
  const TomlReader file = TomlReader::from_file(o.case_file);
  const TomlReader t = file.case_table(
      "fem",
      {"description", "symmetry", "base", "youngs_modulus", "poisson_ratio", "cohesion", "phi",
       "psi", "surcharge", "unit_weight", "k0", "radius", "extent_r", "extent_z", "h_edge", "h_far",
       "growth", "displacement", "increments", "quadrature", "plateau_tolerance", "out_csv",
       "out_vtu", "json", "petsc_options", "half_angle", "wall_friction"});
  if (o.symmetry.empty()) o.symmetry = t.string("symmetry", std::string("axisymmetric"));
  if (o.base.empty()) o.base = t.string("base", std::string("smooth"));
  auto take = [&](std::optional<double>& v, const ParamSpec& spec) {
    if (!v && t.has(spec.key)) v = t.quantity(spec);
  };
  take(o.E, kE);
  take(o.nu, kNu);
  take(o.c, kC);
  take(o.phi, kPhiSpec);
  take(o.psi, kPsi);
  take(o.q, kQ);
  take(o.gamma, kGamma);
  take(o.k0, kK0);
  take(o.radius, kRadius);
  take(o.extent_r, kExtentR);
  take(o.extent_z, kExtentZ);
  take(o.h_edge, kHEdge);
  take(o.h_far, kHFar);
  take(o.growth, kGrowth);
  take(o.settlement, kSettlement);
  take(o.half_angle, kHalfAngle);
  take(o.wall_friction, kWallFriction);
  auto take_int = [&](std::optional<long long>& v, const char* key) {
    if (v || !t.has(key)) return;
    const auto x = t.whole_number(key);
    if (!x) throw InputError(o.case_file + ": " + key + " must be an integer");
    v = *x;
  };
  take_int(o.increments, "increments");
  take_int(o.quadrature, "quadrature");
  if (!o.plateau && t.has("plateau_tolerance")) {
    const auto x = t.table()["plateau_tolerance"].value<double>();
    if (!x) throw InputError(o.case_file + ": plateau_tolerance must be a number");
    o.plateau = *x;
  }
  for (auto [key, target] :
       {std::pair{"out_csv", &o.out_csv}, std::pair{"out_vtu", &o.out_vtu},
        std::pair{"json", &o.json}, std::pair{"petsc_options", &o.petsc_options},
        std::pair{"description", &o.description}})
    if (target->empty() && t.has(key)) *target = t.string(key);
}

fem::PunchProblem build_problem(const FemOptions& o) {
  fem::PunchProblem p;
  if (o.symmetry.empty() || o.symmetry == "axisymmetric")
    p.symmetry = fem::Symmetry::kAxisymmetric;
  else if (o.symmetry == "plane_strain")
    p.symmetry = fem::Symmetry::kPlaneStrain;
  else
    throw InputError("symmetry '" + o.symmetry + "' must be axisymmetric or plane_strain");
  if (o.base.empty() || o.base == "smooth")
    p.rough = false;
  else if (o.base == "rough")
    p.rough = true;
  else
    throw InputError("base '" + o.base + "' must be smooth or rough");
  if (!o.E) throw InputError("Young's modulus E is required (youngs_modulus, e.g. \"10 MPa\")");
  if (!o.phi) throw InputError("friction angle phi is required (--phi, e.g. 30deg)");
  if (!o.radius) throw InputError("radius a is required (--radius, e.g. 42.9mm)");
  const double a = *o.radius;
  p.material = {*o.E, o.nu.value_or(0.3), o.c.value_or(0.0), *o.phi, o.psi.value_or(*o.phi)};
  p.surcharge = o.q.value_or(0.0);
  p.unit_weight = o.gamma.value_or(0.0);
  p.k0 = o.k0.value_or(-1.0);
  const double tip = o.half_angle ? a / std::tan(*o.half_angle) : 0.0;
  p.mesh = {a, o.extent_r.value_or(5.0 * a), o.extent_z.value_or(4.0 * a + tip),
            o.h_edge.value_or(a / 25.0), o.h_far.value_or(0.8 * a), o.growth.value_or(0.25),
            o.half_angle.value_or(0.0)};
  p.wall_friction = o.wall_friction.value_or(0.0);
  if (p.rough && p.wall_friction > 0.0)
    throw InputError("wall friction = " + format_number(p.wall_friction) +
                     " with a rough base: give one of them (rough is full adhesion)");
  p.displacement = o.settlement.value_or(0.05 * a);
  if (o.increments) {
    require_in_range("increments", static_cast<double>(*o.increments), Range::closed(1.0, 1e5));
    p.increments = static_cast<int>(*o.increments);
  }
  if (o.quadrature) p.quadrature = static_cast<int>(*o.quadrature);
  if (o.plateau) p.plateau_tolerance = *o.plateau;
  if (p.material.cohesion == 0.0 && p.surcharge == 0.0 && p.unit_weight == 0.0)
    throw InputError("cohesion, surcharge and unit weight are all zero: no collapse load");
  fem::validate(p);
  return p;
}

// PETSc (and MPI) for the lifetime of one `granpen fem` run.
class PetscSession {
 public:
  explicit PetscSession(const std::string& options) {
    if (PetscInitializeNoArguments() != 0) throw ComputeError("PETSc failed to initialise");
    if (!options.empty() && PetscOptionsInsertString(nullptr, options.c_str()) != 0)
      throw InputError("petsc_options '" + options + "' could not be parsed");
  }
  ~PetscSession() { PetscFinalize(); }
  PetscSession(const PetscSession&) = delete;
  PetscSession& operator=(const PetscSession&) = delete;
};

int run(FemOptions o) {
  merge_case(o);
  OutputSet outputs;  // out_* may come from the case file: declared once it is read
  outputs.input(o.case_file, "case file");
  outputs.declare(o.out_csv, "--csv");
  outputs.declare(o.out_vtu, "--vtu");
  outputs.declare(o.json, "--json");
  const fem::PunchProblem problem = build_problem(o);
  const PetscSession petsc(o.petsc_options);
  int rank = 0;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  const bool strip = problem.symmetry == fem::Symmetry::kPlaneStrain;
  const double a = problem.mesh.intruder_radius;
  if (rank == 0 && !o.quiet)
    std::cout << "granpen fem: " << (strip ? "strip (plane strain)" : "circle (axisymmetric)")
              << (problem.mesh.cone_half_angle > 0.0
                      ? ", pre-embedded cone, half-angle " +
                            format_number(problem.mesh.cone_half_angle / kDegree) +
                            " deg, wall friction " + format_number(problem.wall_friction)
                      : std::string())
              << ", " << (problem.rough ? "rough" : "smooth") << ", phi = "
              << problem.material.phi / kDegree << " deg, c = " << problem.material.cohesion
              << " Pa, q = " << problem.surcharge << " Pa\n";
  auto progress = [&](const fem::IncrementRecord& r) {
    if (o.quiet) return;
    std::printf("  increment %3d  settlement %.4e m (%.4f a)  pressure %.6e Pa  Newton %2d  "
                "cuts %d  yielded points %zu  %.2f s\n",
                r.index, r.displacement, r.displacement / a, r.pressure, r.newton_iterations,
                r.cuts, r.plastic_points, r.seconds);
    std::fflush(stdout);
  };
  const fem::PunchResult res = fem::run_punch(problem, progress);
  if (rank != 0) return res.failure.empty() ? kExitOk : kExitComputeError;

  const double c = problem.material.cohesion, q = problem.surcharge;
  nlohmann::json js;
  js["version"] = kVersion;
  js["input_units"] = input_units_json();
  js["description"] = o.description;
  const bool cone = problem.mesh.cone_half_angle > 0.0;
  js["geometry"] = cone ? (strip ? "wedge" : "cone") : (strip ? "strip" : "circle");
  if (cone) {
    js["half_angle_deg"] = problem.mesh.cone_half_angle / kDegree;
    js["wall_friction"] = problem.wall_friction;
    js["tip_depth_m"] = mesh::cone_tip_depth(problem.mesh);
    const auto& k = res.contact;
    js["contact"] = {{"face_nodes", k.face_nodes},
                     {"tension_nodes", k.tension_nodes},
                     {"reverse_slip_nodes", k.reverse_slip_nodes},
                     {"normal_force_N", k.normal_force},
                     {"tangential_force_N", k.tangential_force},
                     {"tangential_over_normal",
                      k.normal_force != 0.0 ? k.tangential_force / k.normal_force : 0.0}};
  }
  {
    const fem::StagnantZone z = fem::stagnant_zone(problem, res);
    js["rigid_axis_zone"] = {{"threshold", z.threshold},
                             {"tip_depth_m", z.tip_depth},
                             {"apex_depth_m", z.apex_depth},
                             {"half_angle_deg", z.half_angle / kDegree},
                             {"beta_deg", 45.0 - 0.5 * problem.material.phi / kDegree}};
  }
  js["base"] = problem.rough ? "rough" : "smooth";
  js["phi_deg"] = problem.material.phi / kDegree;
  js["psi_deg"] = problem.material.psi / kDegree;
  js["cohesion_Pa"] = c;
  js["surcharge_Pa"] = q;
  js["unit_weight_N_m3"] = problem.unit_weight;
  js["youngs_modulus_Pa"] = problem.material.youngs_modulus;
  js["poisson_ratio"] = problem.material.poisson_ratio;
  js["radius_m"] = a;
  js["mesh"] = {{"nodes", res.nodes},          {"elements", res.elements},
                {"dofs", res.dofs},            {"h_edge_m", problem.mesh.h_edge},
                {"h_far_m", problem.mesh.h_far}, {"min_edge_m", res.min_edge},
                {"extent_r_m", problem.mesh.extent_r}, {"extent_z_m", problem.mesh.extent_z},
                {"quadrature_points", problem.quadrature}};
  js["limit_pressure_Pa"] = res.limit_pressure;
  js["limit_force_N"] = res.limit_force;
  js["limit_criterion"] =
      "pressure at the last increment; plateau = " + std::to_string(problem.plateau_increments) +
      " consecutive increments in which the force rises by less than " +
      std::to_string(problem.plateau_tolerance) + " of itself per nominal increment";
  js["plateau"] = res.plateau;
  double peak = 0.0;
  for (const auto& r : res.curve) peak = std::max(peak, r.pressure);
  js["peak_pressure_Pa"] = peak;
  if (c > 0.0) js["N_c_equivalent"] = (res.limit_pressure - q) / c;
  if (q > 0.0 && c == 0.0) js["N_q_equivalent"] = res.limit_pressure / q;
  // The cone's K_phi = (q_avg + H) / (P + H), H = c cot(phi) (docs/theory/slip-line.md, sec. 6).
  if (cone && problem.material.phi > 0.0) {
    const double H = c / std::tan(problem.material.phi);
    js["K_phi"] = (res.limit_pressure + H) / (q + H);
  }
  js["increments"] = res.curve.size() - 1;
  js["newton_iterations"] = res.newton_iterations;
  js["processes"] = res.processes;
  js["linear_solver"] = res.linear_solver;
  js["seconds"] = res.seconds;
  js["failure"] = res.failure;
  js["citations"] = citations_json(
      cone ? std::vector<std::string_view>{"iikawa2024"}
           : (strip ? std::vector<std::string_view>{"prandtl1920"}
                    : std::vector<std::string_view>{"shield1955"}));

  // A failed run writes nothing (and changes no old file): exit 4 with the reason.
  if (!res.failure.empty()) throw ComputeError(res.failure);
  if (!o.quiet) {
    std::cout << "  limit pressure " << res.limit_pressure << " Pa";
    if (c > 0.0) std::cout << " ((p - q)/c = " << (res.limit_pressure - q) / c << ")";
    if (q > 0.0 && c == 0.0) std::cout << " (p/q = " << res.limit_pressure / q << ")";
    std::cout << (res.plateau ? ", plateau reached" : ", NO plateau (raise displacement)") << "; "
              << res.elements << " elements, " << res.dofs << " dofs, " << res.newton_iterations
              << " Newton iterations, " << res.processes << " process(es), " << res.seconds
              << " s\n";
  }

  if (!o.out_csv.empty()) {
    Table t;
    t.names = {"increment", "settlement_m", "force_N", "pressure_Pa", "newton_iterations",
               "cuts", "yielded_points", "seconds"};
    t.columns.assign(t.names.size(), {});
    for (const auto& r : res.curve) {
      const double row[] = {static_cast<double>(r.index), r.displacement, r.force, r.pressure,
                            static_cast<double>(r.newton_iterations), static_cast<double>(r.cuts),
                            static_cast<double>(r.plastic_points), r.seconds};
      for (std::size_t j = 0; j < t.names.size(); ++j) t.columns[j].push_back(row[j]);
    }
    outputs.write(o.out_csv, to_csv(t));
  }
  if (!o.out_vtu.empty()) {
    // The FE frame is already the VTK convention's (z up, 0 on the surface, tension positive).
    const auto& f = res.fields;
    mesh::VtkContent vc;
    auto [tensor, principal] = mesh::axisymmetric_stress("", f.sigma_rr, f.sigma_zz, f.sigma_tt, f.sigma_rz);
    vc.point_data = {mesh::planar_vector("displacement_m", f.u_r, f.u_z),
                     std::move(tensor),
                     std::move(principal),
                     {"plastic_strain_eq", f.plastic_strain},
                     {"yielded_fraction", f.plastic},
                     {"plastic_rate", f.plastic_rate}};
    vc.field_data = mesh::convention_field_data(
        "finite-element mesh: y = 0 on the surface under the intruder, the axis at x = 0");
    outputs.write(o.out_vtu, mesh::to_vtu(mesh::linear_subdivision(res.mesh), vc));
  }
  if (!o.json.empty()) outputs.write(o.json, js.dump(2) + "\n");
  outputs.commit();
  return kExitOk;
}

const Registration reg{"fem", 35, [](CLI::App& parent) -> Runner {
  auto* sub = parent.add_subcommand(
      "fem", "finite-element cross-check: rigid punch or cone into an elasto-plastic Mohr-Coulomb layer");
  auto o = std::make_shared<FemOptions>();
  sub->add_option("case", o->case_file, "TOML case file ([fem] table; flags override it)");
  sub->add_option("--symmetry", o->symmetry, "axisymmetric (circle) | plane_strain (strip)");
  sub->add_option("--base", o->base, "smooth | rough punch base (default smooth)");
  add_quantity(sub, "--youngs-modulus", o->E, kE);
  add_quantity(sub, "--poisson-ratio", o->nu, kNu);
  add_quantity(sub, "--cohesion", o->c, kC);
  add_quantity(sub, "--phi", o->phi, kPhiSpec);
  add_quantity(sub, "--psi", o->psi, kPsi);
  add_quantity(sub, "--surcharge", o->q, kQ);
  add_quantity(sub, "--unit-weight", o->gamma, kGamma);
  add_quantity(sub, "--k0", o->k0, kK0);
  add_quantity(sub, "--radius", o->radius, kRadius);
  add_quantity(sub, "--extent-r", o->extent_r, kExtentR);
  add_quantity(sub, "--extent-z", o->extent_z, kExtentZ);
  add_quantity(sub, "--h-edge", o->h_edge, kHEdge);
  add_quantity(sub, "--h-far", o->h_far, kHFar);
  add_quantity(sub, "--growth", o->growth, kGrowth);
  add_quantity(sub, "--displacement", o->settlement, kSettlement);
  add_quantity(sub, "--half-angle", o->half_angle, kHalfAngle);
  add_quantity(sub, "--wall-friction", o->wall_friction, kWallFriction);
  sub->add_option("--increments", o->increments, "nominal number of equal increments (20)");
  sub->add_option("--quadrature", o->quadrature, "Gauss points per element: 3 or 6 (6)");
  sub->add_option("--plateau-tolerance", o->plateau, "relative force rise per nominal increment counted as a plateau (1e-3)");
  sub->add_option("--csv", o->out_csv, "load-displacement CSV");
  sub->add_option("--vtu", o->out_vtu, "VTU of displacement, stress and plastic strain");
  sub->add_option("--json", o->json, "JSON summary");
  sub->add_option("--petsc-options", o->petsc_options,
                  "PETSc options, e.g. \"-fem_snes_monitor -fem_pc_type hypre -fem_ksp_type gmres\"");
  sub->add_flag("--quiet", o->quiet, "print nothing on success (errors still go to standard error)");
  return [o] { return run(*o); };
}};

}  // namespace
}  // namespace granpen::app
