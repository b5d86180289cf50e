#include "dem/liggghts_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "dem/rolling.hpp"

namespace granpen::dem {
namespace {

// Same margin as dem::pack: extra grains inserted, removed by the trim.
constexpr double kInsertionMargin = 1.08;
// Same rest-check period as dem::pack's settle(): simulated time between rms-speed checks.
constexpr double kRestCheckEvery = 2.0e-3;  // [s]
// Thermo lines about every this much simulated time.
constexpr double kThermoEvery = 0.01;       // [s]
// LIGGGHTS requires the seeds of its random generators to be primes above 10 000.
constexpr std::uint64_t kLiggghtsMinSeed = 10007;
constexpr std::uint64_t kSeedSpan = 1000000;  // case seeds are folded into [10007, 1 010 007)
// STL facets around the axis: a coarser polygon misses the circle by > 8 %, a finer one only
// slows LIGGGHTS' mesh neighbour search.
constexpr std::size_t kMinSegments = 8;
constexpr std::size_t kMaxSegments = 4096;
// Atom types of the deck: grains, cone mesh, floor.
constexpr int kTypes = 3;

bool is_prime(std::uint64_t n) {
  if (n < 2) return false;
  for (std::uint64_t d = 2; d * d <= n; ++d)
    if (n % d == 0) return false;
  return true;
}

std::uint64_t prime_at_or_above(std::uint64_t n) {
  while (!is_prime(n)) ++n;
  return n;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// "v v v ... " for a peratomtypepair table of kTypes x kTypes with pair-dependent values.
template <class F>
std::string pair_table(F&& value) {
  std::ostringstream o;
  o << kTypes;
  for (int i = 1; i <= kTypes; ++i)
    for (int j = 1; j <= kTypes; ++j) o << ' ' << num(value(i, j));
  return o.str();
}

struct StageFrictions {
  double grain_grain, grain_cone, grain_floor, rolling;
};

// Everything that a LIGGGHTS stage needs after create_box or read_restart: materials, pair
// style, gravity, floor, integrator, the rest criterion's rms speed and thermo.
void write_physics(std::ostringstream& o, const DemCase& c, const StageFrictions& f,
                   double rolling_stiffness, double rolling_damping, long long thermo_every) {
  const auto& k = c.contact;
  auto tf = [&](int i, int j, double gg, double gc, double gf) {
    if (i > j) std::swap(i, j);
    if (i == 1 && j == 1) return gg;
    if (i == 1 && j == 2) return gc;
    if (i == 1 && j == 3) return gf;
    return gc;  // cone-floor, cone-cone, floor-floor: never in contact
  };
  o << "neighbor        " << num(c.run.skin) << " bin\n"
    << "neigh_modify    delay 0\n"
    << "fix m1 all property/global youngsModulus peratomtype";
  for (int i = 0; i < kTypes; ++i) o << " " << num(k.youngs_modulus);
  o << "\nfix m2 all property/global poissonsRatio peratomtype";
  for (int i = 0; i < kTypes; ++i) o << " " << num(k.poisson_ratio);
  o << "\nfix m3 all property/global coefficientRestitution peratomtypepair "
    << pair_table([&](int, int) { return k.restitution; })
    << "\nfix m4 all property/global coefficientFriction peratomtypepair "
    << pair_table([&](int i, int j) { return tf(i, j, f.grain_grain, f.grain_cone, f.grain_floor); })
    << "\nfix m5 all property/global coefficientRollingFriction peratomtypepair "
    << pair_table([&](int, int) { return f.rolling; })
    << "\nfix m6 all property/global coefficientRollingViscousDamping peratomtypepair "
    << pair_table([&](int, int) { return rolling_damping; })
    << "\nfix m7 all property/global rollingStiffness scalar " << num(rolling_stiffness) << "\n"
    << "pair_style      gran model hertz tangential history rolling_friction epsd3\n"
    << "pair_coeff      * *\n"
    << "timestep        " << num(c.run.timestep) << "\n"
    << "fix gravi all gravity " << num(c.run.gravity) << " vector 0.0 0.0 -1.0\n"
    << "fix floor all wall/gran model hertz tangential history rolling_friction epsd3 "
       "primitive type 3 zplane 0.0\n"
    << "fix integr all nve/sphere\n"
    << "# rest criterion of granpen dem pack: number-weighted rms speed of the grains\n"
    << "variable        v2 atom vx*vx+vy*vy+vz*vz\n"
    << "compute         v2mean all reduce ave v_v2\n"
    << "variable        vrms equal sqrt(c_v2mean)\n"
    << "thermo_style    custom step atoms ke v_vrms cpu\n"
    << "thermo          " << thermo_every << "\n"
    << "thermo_modify   lost ignore norm no\n";
}

// Runs at least `min_steps`, then blocks of `block` steps until the rms speed is below the
// rest velocity or `max_blocks` blocks have run (then a warning line: LIGGGHTS goes on).
void write_settle(std::ostringstream& o, const std::string& label, long long min_steps,
                  long long block, long long max_blocks) {
  if (min_steps > 0) o << "run             " << min_steps << "\n";
  o << "variable        " << label << "_i loop " << max_blocks << "\n"
    << "label           " << label << "_loop\n"
    << "run             " << block << "\n"
    << "if              \"${vrms} < ${vrest}\" then \"jump SELF " << label << "_done\"\n"
    << "next            " << label << "_i\n"
    << "jump            SELF " << label << "_loop\n"
    << "print           \"GRANPEN WARNING: " << label
    << " not at rest after pack.max_time (rms speed ${vrms} m/s); going on\"\n"
    << "label           " << label << "_done\n"
    << "variable        " << label << "_step equal step\n"
    << "print           \"GRANPEN: " << label << " done at step ${" << label << "_step}, rms speed ${vrms} m/s\"\n";
}

void facet(std::ostringstream& o, const double (&a)[3], const double (&b)[3], const double (&c)[3]) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (double& x : n) x /= len;
  o << "  facet normal " << num(n[0]) << " " << num(n[1]) << " " << num(n[2]) << "\n    outer loop\n";
  for (const auto* p : {&a, &b, &c})
    o << "      vertex " << num((*p)[0]) << " " << num((*p)[1]) << " " << num((*p)[2]) << "\n";
  o << "    endloop\n  endfacet\n";
}

}  // namespace

double jiang_stiffness_factor() {
  // Jiang: k_r = 0.25 (chi r*)^2 k_n; epsd3: k_r = factor k_n mu_r^2 r*^2 with mu_r = 0.525 chi.
  return kJiangRollingSpring / (kJiangRollingLimit * kJiangRollingLimit);
}

std::string cone_stl(const ConeSpec& cone, std::size_t segments) {
  if (segments < kMinSegments || segments > kMaxSegments)
    throw InputError("--segments = " + std::to_string(segments) + " must be in [" +
                     std::to_string(kMinSegments) + ", " + std::to_string(kMaxSegments) + "]");
  const double h = cone.height();
  const double top = h + cone.shaft_length;
  std::ostringstream o;
  o << "solid granpen_cone\n";
  const double step = 2.0 * std::numbers::pi / static_cast<double>(segments);
  for (std::size_t s = 0; s < segments; ++s) {
    const double a0 = step * static_cast<double>(s), a1 = step * static_cast<double>(s + 1);
    const double x0 = cone.radius * std::cos(a0), y0 = cone.radius * std::sin(a0);
    const double x1 = cone.radius * std::cos(a1), y1 = cone.radius * std::sin(a1);
    const double tip[3] = {0.0, 0.0, 0.0};
    const double r0[3] = {x0, y0, h}, r1[3] = {x1, y1, h};
    facet(o, tip, r1, r0);  // counter-clockwise seen from outside: normal outward and down
    if (cone.shaft_length > 0.0) {
      const double t0[3] = {x0, y0, top}, t1[3] = {x1, y1, top};
      facet(o, r0, r1, t1);
      facet(o, r0, t1, t0);
    }
    const double centre[3] = {0.0, 0.0, top}, c0[3] = {x0, y0, top}, c1[3] = {x1, y1, top};
    facet(o, centre, c0, c1);  // cap, normal +z
  }
  o << "endsolid granpen_cone\n";
  return o.str();
}

LiggghtsDeck liggghts_deck(const DemCase& c, const LiggghtsExportOptions& opt) {
  const auto& k = c.contact;
  if (k.cohesion > 0.0 && !opt.drop_cohesion)
    throw InputError("contact.cohesion = " + format_number(k.cohesion) +
                     " Pa must be 0 for a LIGGGHTS export: LIGGGHTS has no Eq. (6) liquid-bridge "
                     "bond (pass --drop-cohesion to export the dry run of this case)");
  LiggghtsDeck deck;
  deck.cone_stl = cone_stl(c.cone, opt.cone_segments);

  const auto& ps = c.particles;
  const double dt = c.run.timestep;
  const double wsum = std::accumulate(ps.mix_ratio.begin(), ps.mix_ratio.end(), 0.0);
  double mean_volume = 0.0;
  for (std::size_t i = 0; i < ps.diameters.size(); ++i)
    mean_volume += ps.mix_ratio[i] / wsum * std::numbers::pi / 6.0 * std::pow(ps.diameters[i], 3);
  deck.inserted = static_cast<std::size_t>(std::llround(
      kInsertionMargin * c.pack.target_fraction * c.box.width_x * c.box.width_y *
      c.box.layer_height / mean_volume));

  // Rolling: the case's epsd3 parameters, or the closest epsd3 to Jiang's Eq. (5).
  double mu_r = 0.0, kf = kLiggghtsMinRollingStiffness, eta_r = k.epsd3_damping;
  std::string rolling_note;
  switch (k.rolling) {
    case RollingModel::kEpsd3:
      mu_r = k.epsd3_mu_r;
      kf = std::max(k.epsd3_stiffness, kLiggghtsMinRollingStiffness);
      rolling_note = "rolling: epsd3 as in the case (mu_r = " + num(mu_r) + ", rollingStiffness = " +
                     num(kf) + (k.epsd3_stiffness < kLiggghtsMinRollingStiffness
                                    ? " raised from " + num(k.epsd3_stiffness) + " to LIGGGHTS' minimum 1"
                                    : "") +
                     ", damping " + num(eta_r) + "): the same model as granpen's";
      break;
    case RollingModel::kJiang:
      mu_r = kJiangRollingLimit * k.chi;
      rolling_note =
          "rolling: Jiang et al. (2015), Eq. (5), replaced by epsd3 with mu_r = 0.525 chi = " +
          num(mu_r) + " (the same limit torque 0.525 chi r* |F_n|) and rollingStiffness = 1: "
          "Jiang's spring 0.25 (chi r*)^2 k_n is k_r = 0.907 k_n mu_r^2 r*^2, so the epsd3 spring "
          "is 10 % stiffer (LIGGGHTS refuses factors below 1); rolling damping " + num(eta_r) +
          " (contact.epsd3_damping) instead of Jiang's 0.25 (chi r*)^2 gamma_n";
      break;
    case RollingModel::kNone:
      rolling_note = "rolling: none in the case: epsd3 with mu_r = 0 (no rolling torque)";
      break;
    default:  // a model added to the engine after this export was written
      throw InputError("contact.rolling_model = " + std::string(to_string(k.rolling)) +
                       " has no LIGGGHTS mapping in the export (allowed: jiang, epsd3, none)");
  }
  deck.notes.push_back(rolling_note);
  if (k.twisting == TwistingModel::kJiang)
    deck.notes.push_back(
        "twisting: LIGGGHTS has no twisting resistance; granpen's Jiang twisting torque "
        "(Eq. (5), limit 0.65 mu chi r* |F_n|) is absent, so grains spin freely about the contact "
        "normal: a slightly weaker packing, most for ANGULAR (chi = 0.3), negligible for "
        "SPHERICAL (chi = 0.04)");
  if (k.cohesion > 0.0)
    deck.notes.push_back("cohesion: the case's C = " + format_number(k.cohesion) +
                         " Pa is dropped (--drop-cohesion): LIGGGHTS has no Eq. (6) bond (its "
                         "sjkr cohesion acts only on overlapping pairs), so this deck runs the DRY "
                         "case and its force is F_dry, not F_wet");
  deck.notes.push_back(
      "free surface: z_s = box.layer_height (the trim height); granpen's is where the slab solid "
      "fraction falls to half its bulk value, typically within a grain radius of it (use the "
      "study's depth_offset to align)");
  deck.notes.push_back(
      "packing: LIGGGHTS insert/pack (random positions with an overlap check, its own random "
      "generator) instead of granpen's random site insertion: a different realisation of the "
      "same protocol (same count, sizes, mix, region, rest criterion, relax times, trim)");
  deck.notes.push_back(
      "rest: granpen stops with an error when the bed is not at rest after pack.max_time; the "
      "deck prints a warning and goes on");

  // Steps.
  const auto steps = [dt](double t) { return static_cast<long long>(std::llround(t / dt)); };
  const long long block = std::max(1LL, steps(kRestCheckEvery));
  const long long max_blocks = std::max(1LL, static_cast<long long>(std::ceil(c.pack.max_time / (static_cast<double>(block) * dt))));
  const long long thermo = std::max(1LL, steps(kThermoEvery));
  const double travel = c.cone.gap + c.cone.final_depth();
  deck.penetration_steps = static_cast<long long>(std::ceil(travel / (c.cone.speed * dt)));
  deck.force_every = std::max(1LL, static_cast<long long>(std::llround(c.run.force_interval / (c.cone.speed * dt))));
  const double zsurf = c.box.layer_height;
  const double cone_top = zsurf + c.cone.gap + c.cone.height() + c.cone.shaft_length;
  const double hbox = std::max(c.box.height, cone_top) + ps.max_diameter();

  // Seeds: distinct primes > 10 000 derived from the case seed.
  const std::uint64_t base = kLiggghtsMinSeed + (c.pack.seed % kSeedSpan) * 7;
  std::vector<std::uint64_t> seeds;
  std::uint64_t next = base;
  for (std::size_t i = 0; i < ps.diameters.size() + 2; ++i) {
    next = prime_at_or_above(next);
    seeds.push_back(next);
    next += 2;
  }

  std::ostringstream o;
  o << "# LIGGGHTS input deck written by granpen (granpen dem export-liggghts) from the DEM case\n"
    << "#   " << c.source.string() << " (" << c.name << ", material " << c.material.name << ")\n"
    << "# Run in this folder:  mpirun -np N liggghts -in " << kLiggghtsInput << " > run.out\n"
    << "# (not with -screen none: LIGGGHTS 3.8.0 then crashes in insert/pack, writing to no screen)\n"
    << "# Stages: random insertion and settling with the packing parameters (mu = "
    << num(c.pack.friction) << ", chi = " << num(c.pack.chi) << ", C = 0; section 2.3 of\n"
    << "# Iikawa & Katsuragi 2024), switch to the material, relax, trim at z = "
    << num(c.box.layer_height) << " m, relax, cone relax,\n"
    << "# then the cone (" << kLiggghtsConeStl << ", Theta = " << num(c.cone.half_angle * 180.0 / std::numbers::pi)
    << " deg, R = " << num(c.cone.radius) << " m) at " << num(c.cone.speed) << " m/s to a tip depth of "
    << num(c.cone.final_depth()) << " m.\n"
    << "# Output: " << kLiggghtsForceFile << " (fix ave/time: TimeStep, tip height, depth z_p below the free\n"
    << "# surface, F_x, F_y, F_z on the cone, SI; one row = mean over " << deck.force_every
    << " steps = " << num(c.run.force_interval) << " m of travel),\n"
    << "# read by `granpen compare` (reference = [\"" << kLiggghtsForceFile << "\"]) and compare::read_reference;\n"
    << "# layer.dump (id type radius x y z) of the trimmed layer, usable by `granpen dem penetrate --layer`.\n"
    << "# Same as granpen: box, periodicity, floor, grains and size mix, density, E, nu, restitution,\n"
    << "# frictions (grain, floor, cone), Hertz normal + damping (Eqs. 3-4), tangential history with\n"
    << "# the Coulomb cap, gravity, time step, skin, speed, stop depth.\n"
    << "# Differences to granpen's engine:\n";
  for (const auto& n : deck.notes) o << "#  - " << n << "\n";
  o << "\n# ---- parameters (SI) ----\n"
    << "variable        Lx equal " << num(c.box.width_x) << "\n"
    << "variable        Ly equal " << num(c.box.width_y) << "\n"
    << "variable        Hbox equal " << num(hbox) << "\n"
    << "variable        Hins equal " << num(c.box.height) << "   # top of the insertion region\n"
    << "variable        Hlay equal " << num(c.box.layer_height) << "   # trim: centres above are deleted\n"
    << "variable        vrest equal " << num(c.pack.rest_velocity) << "   # at rest below this rms speed\n"
    << "variable        zsurf equal " << num(zsurf) << "\n"
    << "variable        gap equal " << num(c.cone.gap) << "\n"
    << "variable        vcone equal " << num(c.cone.speed) << "\n"
    << "variable        dt equal " << num(dt) << "\n";

  const char* preamble =
      "atom_style      granular\n"
      "atom_modify     map array\n"
      "boundary        p p f\n"
      "newton          off\n"
      "communicate     single vel yes\n"
      "units           si\n"
      "processors      * * 1\n";
  // ---- stage 1: insertion and settling with the packing parameters ----
  o << "\n# ---- stage 1: insertion and settling (packing parameters) ----\n" << preamble
    << "region          domain block 0 ${Lx} 0 ${Ly} 0 ${Hbox} units box\n"
    << "create_box      " << kTypes << " domain   # types: 1 grains, 2 cone, 3 floor\n";
  const double pack_mu_r = kJiangRollingLimit * c.pack.chi;
  write_physics(o, c, {c.pack.friction, c.pack.friction, c.pack.friction, pack_mu_r}, kf, eta_r, thermo);
  std::string dist;
  for (std::size_t i = 0; i < ps.diameters.size(); ++i) {
    o << "fix pts" << i + 1 << " all particletemplate/sphere " << seeds[i] << " atom_type 1 density constant "
      << num(ps.density) << " radius constant " << num(0.5 * ps.diameters[i]) << "\n";
    dist += " pts" + std::to_string(i + 1) + " " + num(ps.mix_ratio[i] / wsum);
  }
  o << "fix pdd all particledistribution/discrete/numberbased " << seeds[ps.diameters.size()] << " "
    << ps.diameters.size() << dist << "\n"
    << "region          insreg block 0 ${Lx} 0 ${Ly} 0 ${Hins} units box\n"
    << "fix ins all insert/pack seed " << seeds[ps.diameters.size() + 1]
    << " distributiontemplate pdd maxattempt 1000 insert_every once overlapcheck yes all_in yes "
       "particles_in_region " << deck.inserted << " region insreg\n"
    << "run             1\n"
    << "unfix           ins\n";
  write_settle(o, "settle", 0, block, max_blocks);
  o << "write_restart   pack.restart\n";

  // ---- stage 2: the material, relax, trim, relax ----
  o << "\n# ---- stage 2: switch to the material, relax, trim, relax ----\nclear\n" << preamble
    << "read_restart    pack.restart\n";
  write_physics(o, c, {k.friction_pp, k.friction_cone, k.friction_floor, mu_r}, kf, eta_r, thermo);
  write_settle(o, "relax", steps(c.pack.min_relax_time), block, max_blocks);
  o << "region          top block INF INF INF INF ${Hlay} INF units box\n"
    << "delete_atoms    region top\n";
  write_settle(o, "relax_trim", steps(c.pack.min_relax_time), block, max_blocks);
  o << "write_dump      all custom layer.dump id type radius x y z\n";
  if (c.cone.relax_time > 0.0)
    o << "run             " << steps(c.cone.relax_time) << "   # cone.relax_time\n";

  // ---- stage 3: the cone ----
  o << "\n# ---- stage 3: the cone, tip at (Lx/2, Ly/2, zsurf + gap), axis +z ----\n"
    << "variable        xc equal 0.5*${Lx}\n"
    << "variable        yc equal 0.5*${Ly}\n"
    << "variable        ztip0 equal ${zsurf}+${gap}\n"
    << "variable        s0 equal step\n"
    << "variable        step0 equal ${s0}\n"
    << "fix cone all mesh/surface/stress file " << kLiggghtsConeStl
    << " type 2 move ${xc} ${yc} ${ztip0} stress on reference_point ${xc} ${yc} ${ztip0}\n"
    << "fix conewall all wall/gran model hertz tangential history rolling_friction epsd3 mesh "
       "n_meshes 1 meshes cone\n"
    << "fix movecone all move/mesh mesh cone linear 0.0 0.0 -${vcone}\n"
    << "variable        ztip equal ${ztip0}-${vcone}*${dt}*(step-${step0})\n"
    << "variable        zp equal ${zsurf}-v_ztip\n"
    << "variable        Fx equal f_cone[1]\n"
    << "variable        Fy equal f_cone[2]\n"
    << "variable        Fz equal f_cone[3]\n"
    << "fix fout all ave/time 1 " << deck.force_every << " " << deck.force_every
    << " v_ztip v_zp v_Fx v_Fy v_Fz file " << kLiggghtsForceFile << "\n"
    << "thermo_style    custom step atoms ke v_zp v_Fz cpu\n"
    << "run             " << deck.penetration_steps << "\n"
    << "print           \"GRANPEN: cone stage done, tip depth ${zp} m\"\n";
  deck.input = o.str();
  return deck;
}

}  // namespace granpen::dem
