#include "compare/fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "compare/coarse_grain.hpp"
#include "core/citations.hpp"
#include "core/input_units.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "core/version.hpp"
#include "mesh/triangulation.hpp"
#include "mesh/vtk_writer.hpp"
#include "slipline/slipline.hpp"
#include "slipline/slipline_field.hpp"
#include "closedform/wg_malt.hpp"

namespace granpen::compare {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kMinN = 10, kMaxN = 2000;
constexpr std::size_t kMinGrid = 8, kMaxGrid = 1000;
constexpr std::size_t kMaxFaceBins = 200;
// The undisturbed layer for the bulk packing fraction: centre heights in [0.2, 0.8] of the
// free surface, radii beyond 2 R (the box if that leaves less than half of it).
constexpr double kBulkLo = 0.2, kBulkHi = 0.8, kBulkExclusion = 2.0;
// The grid reaches this many grain diameters above the initial free surface (heave).
constexpr double kGridAbove = 2.0;
// Densities below this fraction of the bulk count as empty (velocities not shown).
constexpr double kEmptyFraction = 0.1;

double mean_diameter(const dem::Snapshot& s) {
  double sum = 0.0;
  for (const double r : s.radius) sum += 2.0 * r;
  return s.size() ? sum / static_cast<double>(s.size()) : 0.0;
}

// Inside the DEM cone (tip at depth z_p, axis r = 0, z downward): the face z = z_p - r cot Theta
// up to the rim, then the shaft and cap.
bool inside_cone(const dem::Snapshot& s, double r, double z) {
  const double zp = s.depth, th = s.cone.half_angle, R = s.cone.radius;
  if (r > R || z > zp) return false;
  const double top = zp - s.cone.top();
  return z > top && z < zp && (zp - z) >= r / std::tan(th);
}

struct Indicators {
  std::vector<double> speed, moving, with_cone, in_cone, empty;
};

Indicators indicators(const dem::Snapshot& s, const CgFields& f, const std::vector<RzPoint>& pts,
                      double U, double bulk_density, const FieldsOptions& o) {
  Indicators ind;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const bool empty = !(f.density[k] > kEmptyFraction * bulk_density);
    const double sp = empty ? kNaN : std::hypot(f.v_r[k], f.v_z[k]);
    ind.speed.push_back(sp);
    ind.empty.push_back(empty ? 1.0 : 0.0);
    ind.moving.push_back(!empty && sp > o.moving_fraction * U ? 1.0 : 0.0);
    ind.with_cone.push_back(!empty && f.v_z[k] > o.with_cone_fraction * U ? 1.0 : 0.0);
    ind.in_cone.push_back(inside_cone(s, pts[k].r, pts[k].z) ? 1.0 : 0.0);
  }
  return ind;
}

// The DEM fields in the VTK convention (y = -z, tension positive; the coarse-grained stress
// is compression positive in (r, z downward), its velocity positive downward).
std::vector<mesh::NamedField> dem_fields(const CgFields& f, const Indicators& ind) {
  const std::size_t n = f.size();
  std::vector<double> rr(n), yy(n), tt(n), vr(n), vy(n);
  for (std::size_t k = 0; k < n; ++k) {
    rr[k] = -f.sigma_rr[k];
    yy[k] = -f.sigma_zz[k];
    tt[k] = -f.sigma_tt[k];
    vr[k] = ind.empty[k] > 0.0 ? kNaN : f.v_r[k];
    vy[k] = ind.empty[k] > 0.0 ? kNaN : -f.v_z[k];
  }
  auto [tensor, principal] = mesh::axisymmetric_stress("dem_", rr, yy, tt, f.sigma_rz);
  return {std::move(tensor), std::move(principal),
          mesh::planar_vector("dem_velocity_m_s", vr, vy),
          {"dem_speed_m_s", ind.speed},
          {"dem_packing_fraction", f.packing_fraction},
          {"dem_moving", ind.moving},
          {"dem_with_cone", ind.with_cone},
          {"in_dem_cone", ind.in_cone}};
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void validate(const FieldsOptions& o) {
  if (o.width != 0.0) require_in_range("coarse-graining width w", o.width, Range::positive(), 1e3, "mm");
  require_in_range("slip-line refinement n", static_cast<double>(o.n),
                   Range::closed(static_cast<double>(kMinN), static_cast<double>(kMaxN)));
  require_in_range("grid points across r", static_cast<double>(o.grid_n),
                   Range::closed(static_cast<double>(kMinGrid), static_cast<double>(kMaxGrid)));
  require_in_range("moving fraction of the cone speed", o.moving_fraction, Range::open(0.0, 1.0));
  require_in_range("with-cone fraction of the cone speed", o.with_cone_fraction, Range::open(0.0, 1.0));
  require_in_range("cone-face bins", static_cast<double>(o.face_bins),
                   Range::closed(1.0, static_cast<double>(kMaxFaceBins)));
  if (o.surface_probe) require_in_range("surface probe depth", *o.surface_probe, Range::positive(), 1e3, "mm");
  if (o.packing_fraction) require_in_range("packing fraction psi", *o.packing_fraction, Range::open(0.0, 1.0));
}

double bulk_packing_fraction(const dem::Snapshot& s) {
  const double zs = s.free_surface, area_box = s.width_x * s.width_y;
  double excl = kBulkExclusion * s.cone.radius;
  if (std::numbers::pi * excl * excl > 0.5 * area_box) excl = 0.0;
  const double ax = s.has_cone ? s.tip.x : 0.5 * s.width_x, ay = s.has_cone ? s.tip.y : 0.5 * s.width_y;
  double vol = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.z[i] < kBulkLo * zs || s.z[i] > kBulkHi * zs) continue;
    double dx = s.x[i] - ax, dy = s.y[i] - ay;
    dx -= s.width_x * std::round(dx / s.width_x);
    dy -= s.width_y * std::round(dy / s.width_y);
    if (std::hypot(dx, dy) < excl) continue;
    vol += 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius[i], 3);
  }
  const double region = (area_box - std::numbers::pi * excl * excl) * (kBulkHi - kBulkLo) * zs;
  return region > 0.0 ? vol / region : 0.0;
}

FieldsResult side_by_side(const dem::Snapshot& s, const FieldsOptions& o) {
  validate(o);
  if (!s.has_cone) throw InputError("the snapshot has no cone (taken before the cone was placed)");
  if (!(s.depth > 0.0))
    throw InputError("snapshot tip depth z_p = " + format_number(s.depth * 1e3) +
                     " mm must be > 0 mm (the cone must have entered the layer)");
  const double th = s.cone.half_angle, zp = s.depth;
  const double a = std::min(zp * std::tan(th), s.cone.radius);  // R_p, the section at the surface
  const double d_mean = mean_diameter(s);
  const double w = o.width > 0.0 ? o.width : d_mean;
  const double U = std::abs(s.cone_velocity.z);
  if (!(U > 0.0)) throw InputError("the snapshot's cone does not move (speed 0): no plastic indicator");

  // --- the slip-line field for the same cone and material ---
  const double psi = o.packing_fraction.value_or(bulk_packing_fraction(s));
  slipline::Problem prob;
  prob.geometry = slipline::Geometry::kCone;
  prob.half_angle = th;
  prob.phi = o.phi.value_or(s.friction_angle);
  prob.wall_friction = o.wall_friction.value_or(s.friction_cone);
  prob.cohesion = o.cohesion.value_or(0.0);
  prob.unit_weight = o.unit_weight.value_or(s.grain_density * psi * s.gravity);
  const double f_th = prob.phi > 0.0 ? wgmalt::f_theta(th, prob.phi) : 1.0;
  // Virtual pressure P = f(Theta) rho_g psi g z_p, Iikawa & Katsuragi (2024), appendix (Fig. 12).
  prob.surcharge = o.surcharge.value_or(f_th * prob.unit_weight * zp);
  prob.radius = a;
  prob.n = o.n;
  slipline::validate(prob);
  const slipline::Solution sol = slipline::solve(prob);
  const mesh::Triangulation tri = slipline::triangulate(sol);
  const std::vector<mesh::NamedField> sl = slipline::vtk_point_fields(sol, "sl_");

  // --- coarse graining on the net's nodes and on the grid ---
  const CoarseGrainSpec spec = [&] {
    CoarseGrainSpec sp = spec_for(s, w);
    return sp;
  }();
  std::vector<RzPoint> nodes;
  nodes.reserve(sol.nodes.size());
  for (const auto& nd : sol.nodes) nodes.push_back({nd.r, nd.z});
  const CgFields cg_nodes = coarse_grain(s, spec, nodes);
  const double bulk_density = psi * s.grain_density;
  const Indicators ind_nodes = indicators(s, cg_nodes, nodes, U, bulk_density, o);

  mesh::Grid grid;
  const double r_max = 0.5 * std::min(s.width_x, s.width_y);
  grid.nx = o.grid_n;
  grid.dx = r_max / static_cast<double>(o.grid_n - 1);
  grid.dy = grid.dx;
  grid.x0 = 0.0;
  grid.y0 = -kGridAbove * d_mean;
  grid.ny = static_cast<std::size_t>(std::floor((s.free_surface - grid.y0) / grid.dy)) + 1;
  std::vector<RzPoint> gpts;
  gpts.reserve(grid.nx * grid.ny);
  for (std::size_t j = 0; j < grid.ny; ++j)
    for (std::size_t i = 0; i < grid.nx; ++i)
      gpts.push_back({grid.x0 + static_cast<double>(i) * grid.dx, grid.y0 + static_cast<double>(j) * grid.dy});
  const CgFields cg_grid = coarse_grain(s, spec, gpts);
  const Indicators ind_grid = indicators(s, cg_grid, gpts, U, bulk_density, o);

  FieldsResult res;
  // VTU: the net with both fields.
  std::vector<mesh::NamedField> vtu_fields = dem_fields(cg_nodes, ind_nodes);
  // sigma_z_Pa (node_fields order); the vector is kept, not a reference into a temporary.
  const std::vector<double> sl_sz = std::move(slipline::node_fields(sol)[1].values);
  std::vector<double> ratio(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k)
    ratio[k] = sl_sz[k] != 0.0 ? cg_nodes.sigma_zz[k] / sl_sz[k] : kNaN;
  vtu_fields.push_back({"sigma_z_ratio_dem_over_sl", ratio});
  res.vtu = slipline::net_vtu(sol, tri, "sl_", std::move(vtu_fields), false);
  // VTI: the grid with both fields (slip line NaN outside its net).
  {
    mesh::VtkContent vc;
    vc.point_data = mesh::sample_fields(tri, sl, grid, "sl_inside");
    for (auto& f : dem_fields(cg_grid, ind_grid)) vc.point_data.push_back(std::move(f));
    mesh::Grid g = grid;
    mesh::depth_to_elevation(g, vc.point_data);
    vc.field_data = mesh::convention_field_data(
        "DEM layer and slip-line net on a grid: y = 0 on the DEM free surface, the cone axis at x = 0");
    res.vti = mesh::to_vti(g, vc);
  }

  // --- 1. the plastic zone on the free surface ---
  const double probe = o.surface_probe.value_or(w);
  const std::size_t row = static_cast<std::size_t>(std::llround(std::clamp((probe - grid.y0) / grid.dy, 0.0,
                                                                           static_cast<double>(grid.ny - 1))));
  double r_dem = kNaN;
  bool started = false;
  for (std::size_t i = 0; i < grid.nx; ++i) {
    const std::size_t k = row * grid.nx + i;
    if (gpts[k].r < a) continue;  // from the cone's section outwards
    if (ind_grid.moving[k] > 0.0) {
      r_dem = gpts[k].r;
      started = true;
    } else if (started || gpts[k].r > a + 2.0 * w) {
      break;
    }
  }
  const double r_sl = a + sol.extent;
  const bool dem_extent_at_box = std::isfinite(r_dem) && r_dem > r_max - spec.cutoff * w;

  // --- 2. the stagnant zone: grains moving with the cone below its tip (axis column) ---
  double z_with = kNaN;
  for (std::size_t j = 0; j < grid.ny; ++j) {
    const std::size_t k = j * grid.nx;  // r = 0
    if (gpts[k].z < zp) continue;
    if (ind_grid.with_cone[k] > 0.0) z_with = gpts[k].z;
    else break;
  }
  // The dragged zone: on the axis below the tip, V_z above the plastic threshold (contiguous
  // from the tip), and the largest V_z / U there.
  double z_drag = kNaN, vz_max = kNaN;
  for (std::size_t j = 0; j < grid.ny; ++j) {
    const std::size_t k = j * grid.nx;
    if (gpts[k].z < zp || ind_grid.empty[k] > 0.0) continue;
    if (!(cg_grid.v_z[k] > o.moving_fraction * U)) break;
    z_drag = gpts[k].z;
    vz_max = std::isfinite(vz_max) ? std::max(vz_max, cg_grid.v_z[k] / U) : cg_grid.v_z[k] / U;
  }
  double vol_with = 0.0;  // moving with the cone, outside and below the cone's face
  for (std::size_t k = 0; k < gpts.size(); ++k) {
    if (ind_grid.with_cone[k] <= 0.0 || ind_grid.in_cone[k] > 0.0) continue;
    if (gpts[k].r > a || gpts[k].z < zp - gpts[k].r / std::tan(th)) continue;
    const double ring = gpts[k].r > 0.0 ? 2.0 * std::numbers::pi * gpts[k].r * grid.dx
                                        : std::numbers::pi * 0.25 * grid.dx * grid.dx;
    vol_with += ring * grid.dy;
  }
  const double beta_w = sol.wall_half_angle;
  const double z_sl_tip = sol.stagnant_zone ? a / std::tan(beta_w) : kNaN;
  const double vol_sl = sol.stagnant_zone ? std::numbers::pi * a * a / 3.0 * (z_sl_tip - zp) : 0.0;

  // --- 3. the cone face: sigma_z of the slip line, DEM traction per projected area ---
  const std::size_t nb = o.face_bins;
  std::vector<double> bin_fz(nb, 0.0);
  double fz_face = 0.0;
  const double ax = spec.axis_x, ay = spec.axis_y;
  for (const dem::SnapshotContact& c : s.contacts) {
    if (c.j != dem::SnapshotContact::kCone) continue;
    double dx = c.point.x - ax, dy = c.point.y - ay;
    dx -= s.width_x * std::round(dx / s.width_x);
    dy -= s.width_y * std::round(dy / s.width_y);
    const double rc = std::hypot(dx, dy);
    fz_face += -c.force_on_i.z;
    if (rc >= a) continue;
    bin_fz[std::min(nb - 1, static_cast<std::size_t>(rc / a * static_cast<double>(nb)))] += -c.force_on_i.z;
  }
  std::vector<double> bin_pz(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const double r1 = a * static_cast<double>(b) / static_cast<double>(nb);
    const double r2 = a * static_cast<double>(b + 1) / static_cast<double>(nb);
    bin_pz[b] = bin_fz[b] / (std::numbers::pi * (r2 * r2 - r1 * r1));
  }
  std::vector<RzPoint> wall_pts;
  for (const auto& wp : sol.wall) wall_pts.push_back({wp.r, wp.z});
  const CgFields cg_wall = coarse_grain(s, spec, wall_pts);
  res.face.names = {"r_m", "z_m", "sl_sigma_z_Pa", "sl_sigma_n_Pa", "sl_tau_Pa", "sl_p_z_Pa",
                    "dem_sigma_z_Pa", "dem_p_z_Pa"};
  res.face.columns.assign(res.face.names.size(), {});
  const double cot_w = 1.0 / std::tan(beta_w);
  double sum_ratio = 0.0, sl_int = 0.0;
  std::size_t n_ratio = 0;
  for (std::size_t k = 0; k < sol.wall.size(); ++k) {
    const auto& wp = sol.wall[k];
    // vertical force per projected area on a straight wall (as slipline::solve integrates it)
    const double pz_sl = wp.sigma_z + wp.tau_rz * cot_w;
    const double pz_dem = wp.r < a ? bin_pz[std::min(nb - 1, static_cast<std::size_t>(wp.r / a * static_cast<double>(nb)))] : kNaN;
    const double row_v[] = {wp.r, wp.z, wp.sigma_z, wp.sigma_n, wp.tau, pz_sl, cg_wall.sigma_zz[k], pz_dem};
    for (std::size_t j = 0; j < res.face.names.size(); ++j) res.face.columns[j].push_back(row_v[j]);
    if (wp.sigma_z > 0.0) {
      sum_ratio += cg_wall.sigma_zz[k] / wp.sigma_z;
      ++n_ratio;
    }
    if (k + 1 < sol.wall.size()) {  // trapezoid of p_z 2 pi r dr (wall ordered edge -> axis)
      const auto& wn = sol.wall[k + 1];
      const double pn = wn.sigma_z + wn.tau_rz * cot_w;
      sl_int += std::numbers::pi * std::abs(wp.r - wn.r) * (pz_sl * wp.r + pn * wn.r);
    }
  }

  // --- the report ---
  nlohmann::json& js = res.report;
  js["version"] = kVersion;
  js["frame"] = "r from the cone axis, z depth below the initial free surface (downward), v_z > 0 "
                "downward, stresses compression positive [Pa]";
  js["dem"] = {{"material", s.material},
               {"time_s", s.time},
               {"tip_depth_m", zp},
               {"half_angle_deg", th / kDegree},
               {"cone_radius_m", s.cone.radius},
               {"section_radius_a_m", a},
               {"cone_speed_m_per_s", U},
               {"particles", s.size()},
               {"contacts", s.contacts.size()},
               {"mean_diameter_m", d_mean},
               {"bulk_packing_fraction", bulk_packing_fraction(s)},
               {"cone_force_z_N", s.cone_force.z},
               {"cone_face_contacts_force_z_N", fz_face}};
  js["slip_line"] = {{"phi_deg", prob.phi / kDegree},
                     {"wall_friction", prob.wall_friction},
                     {"cohesion_Pa", prob.cohesion},
                     {"packing_fraction_used", psi},
                     {"unit_weight_N_m3", prob.unit_weight},
                     {"f_theta", f_th},
                     {"surcharge_P_Pa", prob.surcharge},
                     {"radius_a_m", a},
                     {"n", prob.n},
                     {"nodes", sol.nodes.size()},
                     {"stagnant_zone", sol.stagnant_zone},
                     {"wall_half_angle_deg", beta_w / kDegree},
                     {"force_N", sol.force},
                     {"folded", sol.fold.folded},
                     {"fold_report", sol.fold.describe()}};
  js["coarse_graining"] = {{"kernel", "3D Gaussian of standard deviation w, averaged over the azimuth "
                                      "about the cone axis (exact, Bessel I0/I1)"},
                           {"width_w_m", w},
                           {"width_over_mean_diameter", w / d_mean},
                           {"cutoff_w", spec.cutoff},
                           {"segment_points", spec.segment_points},
                           {"grid", {{"nr", grid.nx}, {"nz", grid.ny}, {"dr_m", grid.dx}, {"z0_m", grid.y0}}}};
  js["indicators"] = {{"moving", "|V| > " + format_number(o.moving_fraction) + " U"},
                      {"with_cone", "V_z > " + format_number(o.with_cone_fraction) + " U"}};
  js["surface_extent"] = {{"probe_depth_m", gpts[row * grid.nx].z},
                          {"dem_r_m", finite_or_null(r_dem)},
                          {"slip_line_r_m", r_sl},
                          {"ratio_dem_over_sl", finite_or_null(r_dem / r_sl)},
                          {"dem_reaches_box_edge", dem_extent_at_box}};
  js["stagnant_zone"] = {
      {"slip_line_present", sol.stagnant_zone},
      {"slip_line_tip_depth_m", finite_or_null(z_sl_tip)},
      {"slip_line_height_below_tip_m", finite_or_null(z_sl_tip - zp)},
      {"slip_line_volume_below_cone_m3", vol_sl},
      {"dem_with_cone_depth_on_axis_m", finite_or_null(z_with)},
      {"dem_height_below_tip_m", finite_or_null(z_with - zp)},
      {"dem_volume_below_cone_m3", vol_with},
      {"height_ratio_dem_over_sl", finite_or_null((z_with - zp) / (z_sl_tip - zp))},
      {"dem_dragged_depth_on_axis_m", finite_or_null(z_drag)},
      {"dem_dragged_height_below_tip_m", finite_or_null(z_drag - zp)},
      {"dem_max_v_z_over_U_below_tip", finite_or_null(vz_max)}};
  js["cone_face"] = {{"dem_force_z_N", s.cone_force.z},
                     {"slip_line_force_N", sol.force},
                     {"force_ratio_dem_over_sl", sol.force > 0.0 ? nlohmann::json(s.cone_force.z / sol.force) : nlohmann::json()},
                     {"slip_line_integral_p_z_N", sl_int},
                     {"slip_line_faces_force_N", sol.force + sol.rigid_zone_weight},
                     {"mean_sigma_z_ratio_dem_over_sl", n_ratio ? nlohmann::json(sum_ratio / static_cast<double>(n_ratio)) : nlohmann::json()},
                     {"dem_p_z_bins_Pa", bin_pz},
                     {"bins_r_m", a}};
  nlohmann::json cites = citations_json({"iikawa2024", "sokolovskii1965"});
  cites.push_back({{"key", "goldhirsch2010"}, {"ref", "Goldhirsch (2010), Granular Matter 12:239"}});
  cites.push_back({{"key", "weinhart2012"}, {"ref", "Weinhart, Thornton, Luding & Bokhove (2012), Granular Matter 14:289"}});
  cites.push_back({{"key", "abramowitz1964"}, {"ref", "Abramowitz & Stegun (1964), 9.8"}});
  js["citations"] = cites;
  js["input_units"] = input_units_json();
  return res;
}

}  // namespace granpen::compare
