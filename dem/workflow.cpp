#include "dem/workflow.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <limits>
#include <numeric>
#include <string_view>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/citations.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/input_file.hpp"
#include "core/input_units.hpp"
#include "core/progress.hpp"
#include "core/version.hpp"
#include "dem/cone_start.hpp"
#include "dem/snapshot.hpp"
#include "dem/vtk_frames.hpp"

namespace granpen::dem {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMinProgressEvery = 0.05;      // [s] least wall time between progress reports
constexpr double kInsertionMargin = 1.08;       // extra grains inserted, removed by the trim
constexpr double kRestCheckEvery = 2.0e-3;      // [s] simulated time between rest checks
constexpr double kDropColumn = 2.0;             // raised pouring column: height in d_max
constexpr double kSettledFraction = 0.1;        // resting grain: speed < this x sqrt(g d_max)
constexpr char kCheckpointMagic[] = "GRANPEN-DEM-CHECKPOINT";

// The checkpoint's checksum: FNV-1a over its bytes (core/hash.hpp).
std::uint64_t checkpoint_checksum(std::string_view bytes) { return fnv1a64(bytes); }

/// splitmix64: a small, portable, seedable generator (same stream on every platform).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

// `count` radii in the case's number ratio (cumulative rounding, so exactly `count`, the last
// size taking the remainder), shuffled by Fisher-Yates with `rng`: the one size-mix sampler of
// packing and pouring.
std::vector<double> sample_radii(const ParticleSpec& ps, std::size_t count, Rng& rng) {
  const double wsum = std::accumulate(ps.mix_ratio.begin(), ps.mix_ratio.end(), 0.0);
  std::vector<double> radii;
  radii.reserve(count);
  double acc = 0.0;
  for (std::size_t k = 0; k < ps.diameters.size(); ++k) {
    acc += ps.mix_ratio[k] / wsum;
    const auto upto = k + 1 == ps.diameters.size()
                          ? count
                          : std::min(count, static_cast<std::size_t>(std::llround(acc * static_cast<double>(count))));
    while (radii.size() < upto) radii.push_back(0.5 * ps.diameters[k]);
  }
  for (std::size_t i = radii.size(); i > 1; --i)
    std::swap(radii[i - 1], radii[static_cast<std::size_t>(rng.next() % i)]);
  return radii;
}

class Reporter {
 public:
  Reporter(const RunControl& ctl, std::string phase, std::int64_t total, std::int64_t done0)
      : ctl_(ctl), phase_(std::move(phase)), total_(total), done0_(done0), t0_(Clock::now()),
        last_(t0_) {}
  /// What the run waits for (shown after the counts); kept until replaced.
  void set_detail(std::string detail) { detail_ = std::move(detail); }
  void tick(std::int64_t done, std::size_t n, bool force = false) {
    if (!ctl_.progress) return;
    const auto now = Clock::now();
    const double every = std::max(kMinProgressEvery, ctl_.progress_every);
    if (!force && std::chrono::duration<double>(now - last_).count() < every) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    Progress p;
    p.phase = phase_;
    p.done = done;
    p.total = total_;
    p.first = done0_;
    p.particles = n;
    p.detail = detail_;
    p.steps_per_second = el > 0.0 ? static_cast<double>(done - done0_) / el : 0.0;
    p.eta_seconds = p.steps_per_second > 0.0 && total_ > 0
                        ? static_cast<double>(total_ - done) / p.steps_per_second
                        : 0.0;
    ctl_.progress(p);
  }

 private:
  const RunControl& ctl_;
  std::string phase_;
  std::int64_t total_, done0_;  // total 0: not known in advance (settling, pouring)
  Clock::time_point t0_, last_;
  std::string detail_;
};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

nlohmann::json case_json(const DemCase& c, const ContactModel& m) {
  return {{"name", c.name},
          {"source", c.source.string()},
          {"material", c.material.name},
          {"contact_model", m.describe()},
          {"youngs_modulus_Pa", c.contact.youngs_modulus},
          {"poisson_ratio", c.contact.poisson_ratio},
          {"restitution", c.contact.restitution},
          {"friction_pp", c.contact.friction_pp},
          {"friction_floor", c.contact.friction_floor},
          {"friction_cone", c.contact.friction_cone},
          {"chi", c.contact.chi},
          {"cohesion_Pa", c.contact.cohesion},
          {"diameters_m", c.particles.diameters},
          {"mix_ratio", c.particles.mix_ratio},
          {"box_m", {c.box.width_x, c.box.width_y}},
          {"layer_height_m", c.box.layer_height},
          {"cone", {{"half_angle_deg", c.cone.half_angle * 180.0 / std::numbers::pi},
                    {"radius_m", c.cone.radius},
                    {"speed_m_per_s", c.cone.speed},
                    {"shaft_length_m", c.cone.shaft_length},
                    {"stop_depth_m", c.cone.final_depth()}}},
          {"timestep_s", c.run.timestep},
          {"timestep_over_rayleigh", c.run.rayleigh_fraction},
          {"gravity_m_per_s2", c.run.gravity}};
}

std::string mm_per_s(double v) { return format_number(v * 1e3) + " mm/s"; }

/// One settling phase of `pack`: steps on from step `k0` of the phase until the bed is at rest
/// (rms speed below pack.rest_velocity, checked every kRestCheckEvery) after at least
/// `min_time`. `after_step(k)` runs after every step that did not end the phase; when it
/// returns true (stop requested, checkpoint written) settle returns false.
bool settle(System& sys, const DemCase& c, const RunControl& ctl, const std::string& phase,
            double min_time, std::int64_t k0, const std::function<bool(std::int64_t)>& after_step) {
  const double dt = c.run.timestep;
  const auto check = std::max<std::int64_t>(1, std::llround(kRestCheckEvery / dt));
  const auto min_steps = std::llround(min_time / dt);
  const auto max_steps = std::llround(c.pack.max_time / dt);
  Reporter rep(ctl, phase, 0, k0);
  for (std::int64_t k = k0 + 1; k <= max_steps; ++k) {
    sys.step();
    if (k % check == 0) {
      const double v = sys.rms_speed();
      if (k >= min_steps && v < c.pack.rest_velocity) return true;
      rep.set_detail("t = " + format_number(static_cast<double>(k) * dt) + " s of at most " +
                     format_number(c.pack.max_time) + " s, rms speed " + mm_per_s(v) +
                     ", at rest below " + mm_per_s(c.pack.rest_velocity));
    }
    rep.tick(k, sys.particles().size());
    if (after_step && after_step(k)) return false;
  }
  throw ComputeError(phase + ": the bed is not at rest after " + format_number(c.pack.max_time) +
                     " s (rms speed " + format_number(sys.rms_speed() * 1e3) +
                     " mm/s > pack.rest_velocity " + format_number(c.pack.rest_velocity * 1e3) +
                     " mm/s); raise pack.max_time or pack.rest_velocity");
}

// The inputs of a run that shape its trajectory, as (key, value) lines in a fixed order
// ("contact.restitution = 0.5"): what a checkpoint records and --resume compares, one key at a
// time. Numbers are written to the last bit (shortest round-trip form), so any change counts.
class Fingerprint {
 public:
  struct Change {
    std::string key, was, now;
  };
  explicit Fingerprint(const std::string& command) { add("command", "dem " + command); }
  void add(const std::string& key, const std::string& value) { lines_.emplace_back(key, value); }
  void add(const std::string& key, double v, std::string_view unit = "") { add(key, std::vector{v}, unit); }
  void add(const std::string& key, const std::vector<double>& v, std::string_view unit = "") {
    std::string t;
    for (const double x : v) {
      if (!t.empty()) t += ", ";
      t += exact(x);
    }
    if (!unit.empty()) {
      t += ' ';
      t.append(unit);
    }
    add(key, t);
  }
  [[nodiscard]] std::string text() const {
    std::string t;
    for (const auto& [k, v] : lines_) t += k + " = " + v + "\n";
    return t;
  }
  /// Compares a checkpoint's fingerprint text with this one: the first key whose value differs
  /// (or that only one of them has) throws InputError "<where>checkpoint belongs to another
  /// case or run: <key> was <old>, is now <new> ...", unless the key is in `allowed`: those
  /// differences are returned.
  std::vector<Change> compare(const std::string& stored, const std::vector<std::string>& allowed,
                              const std::string& where) const {
    std::vector<std::pair<std::string, std::string>> old;
    std::size_t at = 0;
    while (at < stored.size()) {
      const std::size_t eol = stored.find('\n', at);
      const std::string line = stored.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
      at = eol == std::string::npos ? stored.size() : eol + 1;
      const std::size_t eq = line.find(" = ");
      if (eq == std::string::npos)
        throw FileError(where + "checkpoint is corrupted (fingerprint line \"" + printable(line) + "\")");
      old.emplace_back(line.substr(0, eq), line.substr(eq + 3));
    }
    if (old.empty() || old[0] != lines_[0])
      throw InputError(where + "checkpoint belongs to another command (" +
                       printable(old.empty() ? std::string("none") : old[0].second) + "), this is " +
                       lines_[0].second);
    std::vector<Change> changes;
    for (std::size_t k = 1; k < std::max(old.size(), lines_.size()); ++k) {
      const std::string key = k < lines_.size() ? lines_[k].first : old[k].first;
      const std::string was = k < old.size() && old[k].first == key ? old[k].second : "(not recorded)";
      const std::string now = k < lines_.size() ? lines_[k].second : "(not set)";
      if (was == now) continue;
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) {
        changes.push_back({key, was, now});
        continue;
      }
      throw InputError(where + "checkpoint belongs to another case or run: " + key + " was " +
                       printable(was) + ", is now " + now +
                       "; a resumed run keeps every input that shapes its trajectory" +
                       (key == "cone.stop_depth" ? " (--allow-change stop_depth allows a new stop depth)" : ""));
    }
    return changes;
  }

 private:
  static std::string exact(double v) {
    std::array<char, 32> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), r.ptr);
  }
  // A stored value in a message: at most 80 characters, control bytes as '?'.
  static std::string printable(std::string v) {
    if (v.size() > 80) v = v.substr(0, 77) + "...";
    for (char& ch : v)
      if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) == 0x7f) ch = '?';
    return v;
  }
  std::vector<std::pair<std::string, std::string>> lines_;
};

/// The contact law, material and integration inputs every command's trajectory depends on.
void add_physics(Fingerprint& fp, const DemCase& c) {
  const ContactSpec& s = c.contact;
  fp.add("material", c.material.name);
  fp.add("contact.youngs_modulus", s.youngs_modulus, "Pa");
  fp.add("contact.poisson_ratio", s.poisson_ratio);
  fp.add("contact.restitution", s.restitution);
  fp.add("contact.friction_pp", s.friction_pp);
  fp.add("contact.friction_floor", s.friction_floor);
  fp.add("contact.friction_cone", s.friction_cone);
  fp.add("contact.rolling_shape_chi", s.chi);
  fp.add("contact.rolling_model", std::string(to_string(s.rolling)));
  fp.add("contact.twisting_model", std::string(to_string(s.twisting)));
  fp.add("contact.epsd3_mu_r", s.epsd3_mu_r);
  fp.add("contact.epsd3_stiffness", s.epsd3_stiffness);
  fp.add("contact.epsd3_damping", s.epsd3_damping);
  fp.add("contact.cohesion", s.cohesion, "Pa");
  fp.add("contact.bond_range", s.bond_range);
  fp.add("particles.density", c.particles.density, "kg/m3");
  fp.add("run.timestep", c.run.timestep, "s");
  fp.add("run.gravity", c.run.gravity, "m/s2");
  fp.add("run.skin", c.run.skin, "m");
}

/// The grain sizes (pack and repose draw them from the case).
void add_grains(Fingerprint& fp, const DemCase& c) {
  fp.add("particles.diameters", c.particles.diameters, "m");
  fp.add("particles.mix_ratio", c.particles.mix_ratio);
}

// The checkpoint envelope shared by pack, repose and penetrate (kCheckpointVersion 3):
//   magic '\0' | version u32 | fingerprint (u64 length, text) | the workflow's records |
//   System::serialize | FNV-1a checksum u64 of every preceding byte.
// The fingerprint (Fingerprint::text) starts with the command, so a checkpoint of one command
// is refused by another.
class CheckpointWriter {
 public:
  explicit CheckpointWriter(const Fingerprint& fp) : out_(kCheckpointMagic) {
    out_.push_back('\0');
    put(kCheckpointVersion);
    const std::string text = fp.text();
    put(static_cast<std::uint64_t>(text.size()));
    out_ += text;
  }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof(v));
  }
  void put_text(const std::string& t) { out_ += t; }
  /// Appends the system state and the checksum, then writes the file atomically.
  void finish(const std::filesystem::path& path, const System& sys) {
    sys.serialize(out_);
    put(checkpoint_checksum(out_));
    write_file_atomic(path, out_);
  }

 private:
  std::string out_;
};

class CheckpointReader {
 public:
  /// Reads `path` and checks its magic, version and checksum (FileError naming the file) and
  /// its fingerprint against `expected` (InputError naming the first input that differs, with
  /// its two values; the keys in `allowed` may differ: changes() lists them).
  CheckpointReader(const std::filesystem::path& path, const Fingerprint& expected,
                   const std::vector<std::string>& allowed = {})
      : in_(read_input_bytes(path, kMaxDataInputBytes, "checkpoint")), where_(path.string() + ": ") {
    const std::string magic(kCheckpointMagic);
    if (in_.size() < magic.size() + 1 || in_.compare(0, magic.size(), magic) != 0 ||
        in_[magic.size()] != '\0')
      throw FileError(where_ + "not a granpen DEM checkpoint");
    pos_ = magic.size() + 1;
    std::uint32_t version = 0;
    if (sizeof(version) > in_.size() - pos_) throw FileError(where_ + "checkpoint is truncated");
    std::memcpy(&version, in_.data() + pos_, sizeof(version));
    pos_ += sizeof(version);
    if (version != kCheckpointVersion)
      throw FileError(where_ + "checkpoint version " + std::to_string(version) +
                      ", this granpen reads version " + std::to_string(kCheckpointVersion));
    // The checksum covers every byte before it: a truncated or corrupted file is refused
    // here, before anything of it is used.
    std::uint64_t stored = 0;
    if (in_.size() - pos_ < sizeof(stored)) throw FileError(where_ + "checkpoint is truncated");
    end_ = in_.size() - sizeof(stored);
    std::memcpy(&stored, in_.data() + end_, sizeof(stored));
    if (stored != checkpoint_checksum(std::string_view(in_.data(), end_)))
      throw FileError(where_ + "checkpoint is truncated or corrupted (checksum mismatch)");
    std::uint64_t len = 0;
    get(len);
    if (len > end_ - pos_) throw FileError(where_ + "checkpoint is corrupted (fingerprint past its end)");
    const std::string fp = in_.substr(pos_, len);
    pos_ += len;
    changes_ = expected.compare(fp, allowed, where_);
  }
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (sizeof(v) > end_ - pos_) throw FileError(where_ + "checkpoint is corrupted (record past its end)");
    std::memcpy(&v, in_.data() + pos_, sizeof(v));
    pos_ += sizeof(v);
  }
  /// `n` bytes of text (n <= left()).
  std::string get_text(std::size_t n) {
    if (n > end_ - pos_) throw FileError(where_ + "checkpoint is corrupted (record past its end)");
    std::string t = in_.substr(pos_, n);
    pos_ += n;
    return t;
  }
  [[nodiscard]] std::size_t left() const { return end_ - pos_; }
  [[nodiscard]] const std::string& where() const { return where_; }
  /// The inputs in `allowed` that differ from the checkpoint's.
  [[nodiscard]] const std::vector<Fingerprint::Change>& changes() const { return changes_; }
  /// The system state (into a System built with the run's contact model); nothing may follow.
  void read_system(System& sys) {
    try {
      sys.deserialize(in_.substr(0, end_), pos_);
    } catch (const FileError& e) {
      throw FileError(where_ + e.what());
    }
    if (pos_ != end_) throw FileError(where_ + "checkpoint is corrupted (trailing bytes)");
  }

 private:
  std::string in_;
  std::string where_;
  std::size_t pos_ = 0, end_ = 0;
  std::vector<Fingerprint::Change> changes_;
};

std::int64_t steps_between(double interval, double dt) {
  return interval > 0.0 ? std::max<std::int64_t>(1, std::llround(interval / dt))
                        : std::numeric_limits<std::int64_t>::max();
}

}  // namespace

SystemConfig system_config(const DemCase& c, int threads) {
  SystemConfig s;
  s.width_x = c.box.width_x;
  s.width_y = c.box.width_y;
  s.gravity = c.run.gravity;
  s.timestep = c.run.timestep;
  s.skin = c.run.skin;
  s.density = c.particles.density;
  s.max_overlap = c.run.max_overlap;
  s.threads = threads;
  return s;
}

ContactModel material_model(const DemCase& c) { return ContactModel::from_spec(c.contact); }

ContactModel packing_model(const DemCase& c) {
  ContactSpec s = c.contact;
  s.friction_pp = s.friction_floor = c.pack.friction;
  s.chi = c.pack.chi;
  s.epsd3_mu_r = 0.525 * c.pack.chi;  // Jiang's limit with the packing chi
  s.cohesion = 0.0;
  return ContactModel::from_spec(s);
}

Particles random_insertion(const DemCase& c, std::size_t count, double height, std::uint64_t seed) {
  const auto& ps = c.particles;
  Rng rng{seed};
  const std::vector<double> radii = sample_radii(ps, count, rng);
  // Random sequential addition with rejection (the first version) needs ~1e4-1e5 tries per
  // grain near 0.3 solid fraction, close to its jamming limit (~0.38). Instead: a cubic grid
  // of sites of edge >= the largest diameter, `count` sites drawn at random without
  // replacement, each grain placed uniformly at random inside its site. Grains never overlap
  // (each stays inside its own site; the grid tiles the periodic box exactly), the cost is
  // O(N), and the order is erased by the fall under gravity.
  const double lx = c.box.width_x, ly = c.box.width_y;
  const double dmax = ps.max_diameter();
  const auto nx = static_cast<std::size_t>(std::floor(lx / dmax));
  const auto ny = static_cast<std::size_t>(std::floor(ly / dmax));
  const auto nz = static_cast<std::size_t>(std::floor(height / dmax));
  const std::size_t sites = nx * ny * nz;
  if (sites < radii.size())
    throw InputError("random insertion: " + std::to_string(radii.size()) + " grains do not fit below " +
                     format_number(height * 1e3) + " mm (" + std::to_string(sites) +
                     " sites of the largest diameter " + format_number(dmax * 1e3) +
                     " mm); raise box.height or lower pack.insert_fraction");
  const double ax = lx / static_cast<double>(nx), ay = ly / static_cast<double>(ny);
  const double az = height / static_cast<double>(nz);
  std::vector<std::uint32_t> site(sites);
  std::iota(site.begin(), site.end(), 0U);
  for (std::size_t k = 0; k < radii.size(); ++k)  // partial Fisher-Yates: k-th drawn site
    std::swap(site[k], site[k + static_cast<std::size_t>(rng.next() % (sites - k))]);
  // lowest sites first (ids increase upwards, as with a pour)
  std::sort(site.begin(), site.begin() + static_cast<std::ptrdiff_t>(radii.size()));
  Particles p;
  for (std::size_t k = 0; k < radii.size(); ++k) {
    const double r = radii[k];
    const std::size_t s = site[k];
    const std::size_t ix = s % nx, iy = (s / nx) % ny, iz = s / (nx * ny);
    const double x = (static_cast<double>(ix) + 0.5) * ax + (rng.uniform() - 0.5) * (ax - 2.0 * r);
    const double y = (static_cast<double>(iy) + 0.5) * ay + (rng.uniform() - 0.5) * (ay - 2.0 * r);
    const double z = (static_cast<double>(iz) + 0.5) * az + (rng.uniform() - 0.5) * (az - 2.0 * r);
    p.add(static_cast<std::int64_t>(k) + 1, r, ps.density * 4.0 / 3.0 * std::numbers::pi * r * r * r,
          {x, y, z});
  }
  return p;
}

namespace {

Fingerprint pack_fingerprint(const DemCase& c, std::size_t inserted) {
  Fingerprint fp("pack");
  add_physics(fp, c);
  add_grains(fp, c);
  fp.add("inserted", std::to_string(inserted));
  fp.add("pack.seed", std::to_string(c.pack.seed));
  fp.add("pack.friction", c.pack.friction);
  fp.add("pack.chi", c.pack.chi);
  fp.add("pack.rest_velocity", c.pack.rest_velocity, "m/s");
  fp.add("pack.min_relax_time", c.pack.min_relax_time, "s");
  fp.add("pack.max_time", c.pack.max_time, "s");
  fp.add("box.width_x", c.box.width_x, "m");
  fp.add("box.width_y", c.box.width_y, "m");
  fp.add("box.height", c.box.height, "m");
  fp.add("box.layer_height", c.box.layer_height, "m");
  return fp;
}

}  // namespace

PackResult pack(const DemCase& c, const RunControl& ctl, const ResumeOptions& opt) {
  const auto t0 = Clock::now();
  PackResult res;
  const auto& ps = c.particles;
  const double wsum = std::accumulate(ps.mix_ratio.begin(), ps.mix_ratio.end(), 0.0);
  double mean_volume = 0.0;
  for (std::size_t k = 0; k < ps.diameters.size(); ++k)
    mean_volume += ps.mix_ratio[k] / wsum * std::numbers::pi / 6.0 * std::pow(ps.diameters[k], 3);
  const auto count = static_cast<std::size_t>(std::llround(
      kInsertionMargin * c.pack.target_fraction * c.box.width_x * c.box.width_y * c.box.layer_height / mean_volume));
  Particles p = random_insertion(c, count, c.box.height, c.pack.seed);
  res.inserted = p.size();

  // Three phases (section 2.3): settle with the packing parameters; switch to the material
  // and relax; trim at the layer height and relax again. A checkpoint holds the phase and
  // its step count; the switch and the trim happen at the start of their phase.
  constexpr std::uint32_t kPhases = 3;
  const std::array<ContactModel, kPhases> models{packing_model(c), material_model(c), material_model(c)};
  const std::array<std::string, kPhases> names{"pack: settle", "pack: relax", "pack: relax after trim"};
  const std::array<double, kPhases> min_time{0.0, c.pack.min_relax_time, c.pack.min_relax_time};
  const Fingerprint fp = pack_fingerprint(c, res.inserted);
  std::uint32_t phase = 0;
  std::int64_t k0 = 0;
  std::optional<System> sys;
  if (opt.resume_dir) {
    CheckpointReader in(*opt.resume_dir / "checkpoint.bin", fp);
    in.get(phase);
    in.get(k0);
    if (phase >= kPhases || k0 < 1)
      throw FileError(in.where() + "checkpoint is corrupted (packing phase out of range)");
    sys.emplace(system_config(c, ctl.threads), models[phase], Particles{});
    in.read_system(*sys);
    res.resumed = true;
  } else {
    sys.emplace(system_config(c, ctl.threads), models[0], std::move(p));
  }
  const auto ck_steps = steps_between(c.run.checkpoint_interval, c.run.timestep);
  const std::filesystem::path ck = ctl.out_dir / "checkpoint.bin";
  std::uint32_t cur = phase;
  auto after_step = [&](std::int64_t k) {
    const bool stop = ctl.stop_requested && ctl.stop_requested();
    if (sys->steps() % ck_steps == 0 || stop) {
      CheckpointWriter w(fp);
      w.put(cur);
      w.put(k);
      w.finish(ck, *sys);
    }
    return stop;
  };
  const double h = c.box.layer_height;
  for (cur = phase; cur < kPhases; ++cur) {
    const std::int64_t start = cur == phase ? k0 : 0;
    if (start == 0 && cur == 1) sys->set_model(models[1]);
    if (start == 0 && cur == 2) {
      System& s = *sys;
      s.remove_if([&s, h](std::size_t i) { return s.particles().z[i] > h; });
      s.compute_forces();
    }
    if (!settle(*sys, c, ctl, names[cur], min_time[cur], start, after_step)) {
      res.interrupted = true;
      res.kept = sys->particles().size();
      res.simulated_time = sys->time();
      res.steps = sys->steps();
      res.wall_seconds = seconds_since(t0);
      return res;
    }
  }

  res.kept = sys->particles().size();
  res.stats = layer_stats(sys->particles(), c.box.width_x, c.box.width_y);
  res.simulated_time = sys->time();
  res.steps = sys->steps();
  res.wall_seconds = seconds_since(t0);
  res.layer_file = ctl.out_dir / "layer.dump";
  write_dump(res.layer_file, sys->particles(), c.box.width_x, c.box.width_y, c.box.height, sys->steps());
  write_vtp(ctl.out_dir / "layer.vtp", sys->particles(),
            {0.5 * c.box.width_x, 0.5 * c.box.width_y, res.stats.free_surface,
             "packed layer: y = 0 on its free surface, the box centre (the cone axis) at x = z = 0"});
  res.summary = {{"version", kVersion},
                 {"citations", citations_json(material_model(c).citations())},
                 {"command", "dem pack"},
                 {"case", case_json(c, material_model(c))},
                 {"input_units", input_units_json()},
                 {"threads", ctl.threads},
                 {"resumed", res.resumed},
                 {"inserted", res.inserted},
                 {"kept", res.kept},
                 {"packing_fraction", res.stats.packing_fraction},
                 {"free_surface_m", res.stats.free_surface},
                 {"top_m", res.stats.top},
                 {"simulated_time_s", res.simulated_time},
                 {"steps", res.steps},
                 {"wall_s", res.wall_seconds},
                 {"warnings", c.warnings},
                 {"layer_file", res.layer_file.string()}};
  write_file_atomic(ctl.out_dir / "summary.json", res.summary.dump(2) + "\n");
  return res;
}

namespace {

Fingerprint repose_fingerprint(const DemCase& c) {
  Fingerprint fp("repose");
  add_physics(fp, c);
  add_grains(fp, c);
  fp.add("repose.particles", std::to_string(c.repose.particles));
  fp.add("repose.disk_radius", c.repose.disk_radius, "m");
  fp.add("repose.pour_height", c.repose.pour_height, "m");
  fp.add("repose.pour_radius", c.repose.pour_radius, "m");
  if (c.repose.drop_height) fp.add("repose.drop_height", *c.repose.drop_height, "m");
  else fp.add("repose.drop_height", "none");
  fp.add("pack.seed", std::to_string(c.pack.seed));
  fp.add("pack.rest_velocity", c.pack.rest_velocity, "m/s");
  fp.add("pack.max_time", c.pack.max_time, "s");
  return fp;
}

}  // namespace

namespace {

// The sand-pile test in named steps: its geometry, the pouring column's sites, the rough base,
// the pour itself (batches, rest and fall-off checks, checkpoints) and the measurement.

struct ReposeGeometry {
  double dmax = 0.0;
  double disk_r = 0.0;
  double width = 0.0;   // periodic box edge: grains on the disk never meet their images
  double cx = 0.0, cy = 0.0;
  double pour_r = 0.0;
  bool raised = false;  // repose.drop_height: the column follows the pile
  double z_top = 0.0;   // top of the column (relative to its bottom when raised)
  double z_lo = 0.0;    // bottom of a fixed column
};

// Fixed column: pour_height/2 .. pour_height. Raised column (repose.drop_height): kDropColumn
// d_max tall, its bottom drop_height above the resting pile (set before every batch).
ReposeGeometry repose_geometry(const DemCase& c) {
  const auto& rp = c.repose;
  ReposeGeometry g;
  g.dmax = c.particles.max_diameter();
  g.disk_r = rp.disk_radius;
  g.width = 2.0 * g.disk_r + 8.0 * g.dmax;
  g.cx = g.cy = 0.5 * g.width;
  g.pour_r = std::min(rp.pour_radius, g.disk_r);
  g.raised = rp.drop_height.has_value();
  g.z_top = g.raised ? kDropColumn * g.dmax : rp.pour_height;
  g.z_lo = g.raised ? 0.0 : 0.5 * rp.pour_height;
  if (g.pour_r < g.dmax)
    throw InputError("repose.pour_radius " + format_number(g.pour_r * 1e3) +
                     " mm is smaller than the largest diameter " + format_number(g.dmax * 1e3) + " mm");
  if (g.z_top - g.z_lo < g.dmax)
    throw InputError("repose.pour_height " + format_number(g.z_top * 1e3) + " mm leaves no room for a pouring column");
  return g;
}

// Sites of the pouring column: a grid of edge d_max inside the cylinder, z in [z_lo, z_top]
// (relative to the column's bottom).
std::vector<Vec3> column_sites(const ReposeGeometry& g) {
  std::vector<Vec3> sites;
  const auto nxy = static_cast<std::ptrdiff_t>(std::floor(g.pour_r / g.dmax));
  const auto nzs = static_cast<std::size_t>(std::floor((g.z_top - g.z_lo) / g.dmax));
  for (std::size_t iz = 0; iz < nzs; ++iz)
    for (std::ptrdiff_t iy = -nxy; iy < nxy; ++iy)
      for (std::ptrdiff_t ix = -nxy; ix < nxy; ++ix) {
        const double sx = (static_cast<double>(ix) + 0.5) * g.dmax;
        const double sy = (static_cast<double>(iy) + 0.5) * g.dmax;
        if (std::hypot(sx, sy) + 0.5 * g.dmax > g.pour_r) continue;
        sites.push_back({g.cx + sx, g.cy + sy, (static_cast<double>(iz) + 0.5) * g.dmax});
      }
  if (sites.empty()) throw InputError("repose: the pouring column holds no grain; raise repose.pour_radius");
  return sites;
}

double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// Rough base: one layer of fixed grains of the case's sizes glued on the disk (a smooth disk
// lets single spheres roll off), ids from first_id. Returns the mean top of the layer, from
// which the pile height is measured.
double glue_rough_base(System& sys, const ParticleSpec& ps, const ReposeGeometry& g,
                       std::int64_t first_id, Rng& rng) {
  Particles base;
  double base_top = 0.0;
  const auto nb = static_cast<std::ptrdiff_t>(std::ceil(g.disk_r / g.dmax));
  for (std::ptrdiff_t iy = -nb; iy < nb; ++iy)
    for (std::ptrdiff_t ix = -nb; ix < nb; ++ix) {
      const double sx = (static_cast<double>(ix) + 0.5) * g.dmax, sy = (static_cast<double>(iy) + 0.5) * g.dmax;
      if (std::hypot(sx, sy) + 0.5 * g.dmax > g.disk_r) continue;
      const double r = 0.5 * ps.diameters[static_cast<std::size_t>(rng.next() % ps.diameters.size())];
      const double jitter = g.dmax - 2.0 * r;
      const double x = g.cx + sx + (rng.uniform() - 0.5) * jitter;
      const double y = g.cy + sy + (rng.uniform() - 0.5) * jitter;
      base.add(first_id + static_cast<std::int64_t>(base.size()), r, sphere_mass(ps.density, r), {x, y, r});
      base_top += 2.0 * r;
    }
  if (base.size() > 0) base_top /= static_cast<double>(base.size());
  sys.add_particles(base, /*fixed=*/true);
  return base_top;
}

// The pour: grains of `radii` (ids 1..count) dropped in batches of half the column's sites.
// Its state (generator, counters, column bottom) is what a checkpoint keeps beside the system.
class Pour {
 public:
  Pour(System& sys, const DemCase& c, const ReposeGeometry& g, std::vector<Vec3> sites,
       std::vector<double> radii, double base_top, Rng rng)
      : sys_(sys), c_(c), g_(g), sites_(std::move(sites)), radii_(std::move(radii)),
        base_top_(base_top), rng_(rng),
        batch_(std::max<std::size_t>(1, sites_.size() / 2)),
        settled_speed_(kSettledFraction * std::sqrt(c.run.gravity * g.dmax)),
        col_lo_(g.raised ? base_top + *c.repose.drop_height : g.z_lo) {}

  [[nodiscard]] std::size_t poured() const { return next_; }
  [[nodiscard]] std::size_t count() const { return radii_.size(); }
  [[nodiscard]] bool all_poured() const { return next_ >= radii_.size(); }
  [[nodiscard]] std::int64_t steps_since_batch() const { return since_batch_; }
  void count_step() { ++since_batch_; }

  // Drops the next batch at the column's current bottom.
  void batch() {
    std::vector<std::size_t> pick(sites_.size());
    std::iota(pick.begin(), pick.end(), std::size_t{0});
    const std::size_t k = std::min(batch_, radii_.size() - next_);
    for (std::size_t q = 0; q < k; ++q)
      std::swap(pick[q], pick[q + static_cast<std::size_t>(rng_.next() % (pick.size() - q))]);
    Particles more;
    for (std::size_t q = 0; q < k; ++q, ++next_) {
      const double r = radii_[next_];
      const Vec3& s0 = sites_[pick[q]];
      const double jitter = g_.dmax - 2.0 * r;
      const double x = s0.x + (rng_.uniform() - 0.5) * jitter;
      const double y = s0.y + (rng_.uniform() - 0.5) * jitter;
      const double z = col_lo_ + s0.z + (rng_.uniform() - 0.5) * jitter;
      more.add(static_cast<std::int64_t>(next_) + 1, r, sphere_mass(c_.particles.density, r), {x, y, z});
    }
    sys_.add_particles(more);
    since_batch_ = 0;
  }

  // At a rest check with grains left: drops the next batch once every grain is below the
  // column (moving the raised column to drop_height above the resting pile); throws if the pile
  // has blocked the column for pack.max_time. Returns whether a batch was dropped.
  bool batch_if_room(std::int64_t max_steps_waiting) {
    const auto& p = sys_.particles();
    double zmax = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i) zmax = std::max(zmax, p.z[i] + p.radius[i]);
    const double lo = g_.raised ? resting_top() + *c_.repose.drop_height : g_.z_lo;
    if (zmax < lo) {
      col_lo_ = lo;
      batch();
      return true;
    }
    if (since_batch_ > max_steps_waiting)
      throw ComputeError("repose: the pile reached the pouring column (top " + format_number(zmax * 1e3) +
                         " mm above " + format_number(lo * 1e3) + " mm) for " +
                         format_number(c_.pack.max_time) + " s; raise repose.pour_height (or set " +
                         "repose.drop_height) or lower repose.particles");
    return false;
  }

  // Root-mean-square speed of the poured grains (the base excluded).
  [[nodiscard]] double rms_speed() const {
    const auto& q = sys_.particles();
    const auto max_id = static_cast<std::int64_t>(radii_.size());
    double s2 = 0.0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.id[i] > max_id) continue;
      s2 += q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i];
      ++k;
    }
    return k > 0 ? std::sqrt(s2 / static_cast<double>(k)) : 0.0;
  }

  void save(CheckpointWriter& w) const {
    w.put(rng_.s);
    w.put(static_cast<std::uint64_t>(next_));
    w.put(since_batch_);
    w.put(col_lo_);
  }
  void load(CheckpointReader& in) {
    std::uint64_t next64 = 0;
    in.get(rng_.s);
    in.get(next64);
    in.get(since_batch_);
    in.get(col_lo_);
    if (next64 > radii_.size() || since_batch_ < 0 || !std::isfinite(col_lo_))
      throw FileError(in.where() + "checkpoint is corrupted (pour counters out of range)");
    next_ = static_cast<std::size_t>(next64);
  }

 private:
  // The top of the resting pile: the highest top of the poured grains on the disk that move
  // slower than kSettledFraction sqrt(g d_max) (falling grains excluded), at least the base.
  [[nodiscard]] double resting_top() const {
    const auto& q = sys_.particles();
    const auto max_id = static_cast<std::int64_t>(radii_.size());
    double top = base_top_;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (q.id[i] > max_id || std::hypot(q.x[i] - g_.cx, q.y[i] - g_.cy) >= g_.disk_r) continue;
      const double v2 = q.vx[i] * q.vx[i] + q.vy[i] * q.vy[i] + q.vz[i] * q.vz[i];
      if (v2 < settled_speed_ * settled_speed_) top = std::max(top, q.z[i] + q.radius[i]);
    }
    return top;
  }

  System& sys_;
  const DemCase& c_;
  const ReposeGeometry& g_;
  std::vector<Vec3> sites_;
  std::vector<double> radii_;
  double base_top_;
  Rng rng_;
  std::size_t batch_;
  double settled_speed_;
  double col_lo_;  // bottom of the column [m]
  std::size_t next_ = 0;
  std::int64_t since_batch_ = 0;
};

// The pile at rest: the surface profile (highest grain top in radial bins of width d_max over
// the disk), the height at the axis above the base, atan(H/R) and the slope of a line fitted to
// the profile between 0.25 and 0.75 R.
void measure_pile(const Particles& p, const ReposeGeometry& g, std::int64_t max_id, double base_top,
                  ReposeResult& res) {
  const auto nbins = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(g.disk_r / g.dmax)));
  const double bw = g.disk_r / static_cast<double>(nbins);
  std::vector<double> top(nbins, -1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i] - g.cx, p.y[i] - g.cy);
    if (p.id[i] > max_id || p.z[i] < 0.0 || rho >= g.disk_r) continue;
    ++res.on_disk;
    const auto b = std::min(nbins - 1, static_cast<std::size_t>(rho / bw));
    top[b] = std::max(top[b], p.z[i] + p.radius[i]);
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t nfit = 0;
  for (std::size_t b = 0; b < nbins; ++b) {
    if (top[b] < 0.0) continue;
    const double rc = (static_cast<double>(b) + 0.5) * bw;
    res.profile.emplace_back(rc, top[b]);
    if (rc < 0.25 * g.disk_r || rc > 0.75 * g.disk_r) continue;  // away from the apex and the rim
    sx += rc; sy += top[b]; sxx += rc * rc; sxy += rc * top[b];
    ++nfit;
  }
  res.pile_height = top[0] > base_top ? top[0] - base_top : 0.0;
  res.angle_height = std::atan(res.pile_height / g.disk_r);
  if (nfit >= 2) {
    const double nf = static_cast<double>(nfit);
    const double slope = (nf * sxy - sx * sy) / (nf * sxx - sx * sx);
    res.angle_fit = std::atan(-slope);
  } else {
    res.angle_fit = std::numeric_limits<double>::quiet_NaN();
  }
}

// pile.vtp, profile.csv and summary.json of a finished pile.
void write_pile_outputs(const DemCase& c, const RunControl& ctl, const ContactModel& model,
                        const ReposeGeometry& g, const Particles& p, double base_top, ReposeResult& res) {
  write_vtp(ctl.out_dir / "pile.vtp", p,
            {g.cx, g.cy, 0.0, "sand pile: y = 0 on the floor, the disk centre at x = z = 0"});
  Table t;
  t.names = {"rho_m", "top_m"};
  t.columns.assign(2, {});
  for (const auto& [rc, z] : res.profile) {
    t.columns[0].push_back(rc);
    t.columns[1].push_back(z);
  }
  write_csv(ctl.out_dir / "profile.csv", t);
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto& drop = c.repose.drop_height;
  res.summary = {{"version", kVersion},
                 {"citations", citations_json(model.citations())},
                 {"command", "dem repose"},
                 {"case", case_json(c, model)},
                 {"input_units", input_units_json()},
                 {"threads", ctl.threads},
                 {"resumed", res.resumed},
                 {"disk_radius_m", g.disk_r},
                 {"pour_height_m", g.z_top},
                 {"pour_radius_m", g.pour_r},
                 {"drop_height_m", drop ? nlohmann::json(*drop) : nlohmann::json(nullptr)},
                 {"poured", res.poured},
                 {"on_disk", res.on_disk},
                 {"pile_height_m", res.pile_height},
                 {"base_layer_top_m", base_top},
                 {"angle_of_repose_deg", res.angle_height * kDeg},
                 {"angle_profile_fit_deg", std::isfinite(res.angle_fit) ? nlohmann::json(res.angle_fit * kDeg)
                                                                        : nlohmann::json(nullptr)},
                 {"simulated_time_s", res.simulated_time},
                 {"steps", res.steps},
                 {"wall_s", res.wall_seconds},
                 {"warnings", c.warnings}};
  write_file_atomic(ctl.out_dir / "summary.json", res.summary.dump(2) + "\n");
}

}  // namespace

ReposeResult repose(const DemCase& c, const RunControl& ctl, const ResumeOptions& opt) {
  const auto t0 = Clock::now();
  ReposeResult res;
  const ReposeGeometry g = repose_geometry(c);
  std::vector<Vec3> sites = column_sites(g);
  const auto count = static_cast<std::size_t>(c.repose.particles);
  Rng rng{c.pack.seed};
  std::vector<double> radii = sample_radii(c.particles, count, rng);

  SystemConfig cfg = system_config(c, ctl.threads);
  cfg.width_x = cfg.width_y = g.width;
  cfg.floor_radius = g.disk_r;
  cfg.floor_cx = g.cx;
  cfg.floor_cy = g.cy;
  const ContactModel model = material_model(c);
  System sys(cfg, model, Particles{});
  const auto max_id = static_cast<std::int64_t>(count);
  const double base_top = glue_rough_base(sys, c.particles, g, max_id + 1, rng);
  Pour pour(sys, c, g, std::move(sites), std::move(radii), base_top, rng);

  // A checkpoint holds the pour's state and the system; the setup above (sites, sizes, base
  // layer) is redone on resume, the system state then replaces it.
  const Fingerprint fp = repose_fingerprint(c);
  if (opt.resume_dir) {
    CheckpointReader in(*opt.resume_dir / "checkpoint.bin", fp);
    pour.load(in);
    in.read_system(sys);
    res.resumed = true;
  }
  const double dt = c.run.timestep;
  const auto check = std::max<std::int64_t>(1, std::llround(kRestCheckEvery / dt));
  const auto max_steps_waiting = std::llround(c.pack.max_time / dt);
  const auto ck_steps = steps_between(c.run.checkpoint_interval, dt);
  const std::filesystem::path ck = ctl.out_dir / "checkpoint.bin";
  Reporter rep(ctl, "repose", 0, sys.steps());
  auto detail = [&rep, &pour](const std::string& more) {
    rep.set_detail("poured " + std::to_string(pour.poured()) + "/" + std::to_string(pour.count()) +
                   " grains" + more);
  };
  if (!res.resumed) pour.batch();
  detail("");
  const double fall_z = -2.0 * g.dmax;
  while (true) {
    sys.step();
    pour.count_step();
    rep.tick(sys.steps(), sys.particles().size());
    if (sys.steps() % check == 0) {
      sys.remove_if([&sys, fall_z](std::size_t i) { return sys.particles().z[i] < fall_z; });
      if (!pour.all_poured()) {
        if (pour.batch_if_room(max_steps_waiting)) detail("");
      } else {
        const double v = pour.rms_speed();
        if (v < c.pack.rest_velocity) break;
        if (pour.steps_since_batch() > max_steps_waiting)
          throw ComputeError("repose: the pile is not at rest " + format_number(c.pack.max_time) +
                             " s after the last batch (rms speed " + format_number(v * 1e3) +
                             " mm/s > pack.rest_velocity " + format_number(c.pack.rest_velocity * 1e3) +
                             " mm/s); raise pack.max_time or pack.rest_velocity");
        detail(", rms speed " + mm_per_s(v) + ", at rest below " + mm_per_s(c.pack.rest_velocity));
      }
    }
    const bool stop = ctl.stop_requested && ctl.stop_requested();
    if (sys.steps() % ck_steps == 0 || stop) {
      CheckpointWriter w(fp);
      pour.save(w);
      w.finish(ck, sys);
    }
    if (stop) {
      res.poured = pour.poured();
      res.interrupted = true;
      res.simulated_time = sys.time();
      res.steps = sys.steps();
      res.wall_seconds = seconds_since(t0);
      return res;
    }
  }
  rep.tick(sys.steps(), sys.particles().size(), true);
  res.poured = pour.poured();
  measure_pile(sys.particles(), g, max_id, base_top, res);
  res.simulated_time = sys.time();
  res.steps = sys.steps();
  res.wall_seconds = seconds_since(t0);
  write_pile_outputs(c, ctl, model, g, sys.particles(), base_top, res);
  return res;
}

namespace {

struct PenetrateState {
  double free_surface = 0.0;
  std::int64_t relax_steps = 0, total_steps = 0, row_steps = 0, done = 0;
  // sums of the samples since the last row (a run that reaches its stop depth between two rows
  // writes the partial row into force_depth.csv only: the checkpoint keeps the sums, so that a
  // run extended to a later stop depth continues exactly as a longer run would)
  double sum_fx = 0.0, sum_fy = 0.0, sum_fz = 0.0;
  std::int64_t samples = 0;
  std::vector<ForceRow> rows;
  // The changes --allow-change accepted on earlier resumes, oldest first: "key\tfrom\tto\n".
  std::string changes;
};

// The layer as read (box, ids, radii, positions): FNV-1a of their bytes, in hex.
std::string layer_hash(const Layer& layer) {
  std::string bytes;
  auto add = [&bytes](const auto& v) {
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  add(std::array{layer.width_x, layer.width_y});
  add(layer.id); add(layer.radius); add(layer.x); add(layer.y); add(layer.z);
  std::array<char, 17> hex{};
  const auto r = std::to_chars(hex.data(), hex.data() + 16, fnv1a64(bytes), 16);
  return "fnv1a64 " + std::string(hex.data(), r.ptr);
}

// The stop depth comes last: the one input --allow-change stop_depth lets a resume change.
constexpr char kStopDepthKey[] = "cone.stop_depth";

Fingerprint penetrate_fingerprint(const DemCase& c, const Layer& layer, double stop) {
  Fingerprint fp("penetrate");
  add_physics(fp, c);
  fp.add("layer.particles", std::to_string(layer.id.size()));
  fp.add("layer.content", layer_hash(layer));
  fp.add("cone.half_angle", c.cone.half_angle, "rad");
  fp.add("cone.radius", c.cone.radius, "m");
  fp.add("cone.shaft_length", c.cone.shaft_length, "m");
  fp.add("cone.speed", c.cone.speed, "m/s");
  fp.add("cone.gap", c.cone.gap, "m");
  fp.add("cone.relax_time", c.cone.relax_time, "s");
  fp.add("run.force_interval", c.run.force_interval, "m");
  fp.add(kStopDepthKey, stop, "m");
  return fp;
}

void write_checkpoint(const std::filesystem::path& path, const Fingerprint& fp, const System& sys,
                      const PenetrateState& st) {
  CheckpointWriter w(fp);
  w.put(static_cast<std::uint64_t>(st.changes.size()));
  w.put_text(st.changes);
  w.put(st.free_surface); w.put(st.relax_steps); w.put(st.total_steps); w.put(st.row_steps); w.put(st.done);
  w.put(st.sum_fx); w.put(st.sum_fy); w.put(st.sum_fz); w.put(st.samples);
  w.put(static_cast<std::uint64_t>(st.rows.size()));
  for (const auto& r : st.rows) w.put(r);
  w.finish(path, sys);
}

/// Restores the state; returns the allowed differences of the fingerprint.
std::vector<Fingerprint::Change> read_checkpoint(const std::filesystem::path& path, const Fingerprint& fp,
                                                 const std::vector<std::string>& allowed, System& sys,
                                                 PenetrateState& st) {
  const std::size_t n_layer = sys.particles().size();
  CheckpointReader in(path, fp, allowed);
  std::uint64_t nchanges = 0;
  in.get(nchanges);
  if (nchanges > in.left()) throw FileError(in.where() + "checkpoint is corrupted (change log past its end)");
  st.changes = in.get_text(static_cast<std::size_t>(nchanges));
  in.get(st.free_surface); in.get(st.relax_steps); in.get(st.total_steps);
  in.get(st.row_steps); in.get(st.done);
  in.get(st.sum_fx); in.get(st.sum_fy); in.get(st.sum_fz); in.get(st.samples);
  std::uint64_t nrows = 0;
  in.get(nrows);
  if (nrows > in.left() / sizeof(ForceRow))
    throw FileError(in.where() + "checkpoint is corrupted (force rows past its end)");
  st.rows.resize(nrows);
  for (auto& r : st.rows) in.get(r);
  if (!(st.row_steps > 0 && st.relax_steps >= 0 && st.done >= 0 && st.done <= st.total_steps &&
        st.samples >= 0))
    throw FileError(in.where() + "checkpoint is corrupted (step counters out of range)");
  in.read_system(sys);
  if (sys.particles().size() != n_layer)
    throw InputError(in.where() + "checkpoint belongs to another case or layer (" +
                     std::to_string(sys.particles().size()) + " particles, the layer has " +
                     std::to_string(n_layer) + ")");
  return in.changes();
}

/// The change log of PenetrateState as JSON: [{"parameter", "from", "to"}, ...], oldest first.
nlohmann::json change_log_json(const std::string& log) {
  nlohmann::json out = nlohmann::json::array();
  std::size_t at = 0;
  while (at < log.size()) {
    const std::size_t eol = std::min(log.find('\n', at), log.size());
    const std::string line = log.substr(at, eol - at);
    at = eol + 1;
    const std::size_t t1 = line.find('\t'), t2 = t1 == std::string::npos ? t1 : line.find('\t', t1 + 1);
    if (t2 == std::string::npos) continue;  // (only written by write_checkpoint: not reached)
    out.push_back({{"parameter", line.substr(0, t1)},
                   {"from", line.substr(t1 + 1, t2 - t1 - 1)},
                   {"to", line.substr(t2 + 1)}});
  }
  return out;
}

/// The keys of the fingerprint that `names` (--allow-change) lets a resume change.
std::vector<std::string> allowed_changes(const std::vector<std::string>& names) {
  std::vector<std::string> keys;
  for (const auto& name : names) {
    if (name != "stop_depth")
      throw InputError("--allow-change " + name + ": only stop_depth may change when a run is resumed");
    keys.emplace_back(kStopDepthKey);
  }
  return keys;
}

void write_rows(const std::filesystem::path& path, const std::vector<ForceRow>& rows) {
  Table t;
  t.names = {"depth_m", "F_z_N", "F_x_N", "F_y_N", "time_s"};
  t.columns.assign(5, {});
  for (const auto& r : rows) {
    t.columns[0].push_back(r.depth);
    t.columns[1].push_back(r.fz);
    t.columns[2].push_back(r.fx);
    t.columns[3].push_back(r.fy);
    t.columns[4].push_back(r.time);
  }
  write_csv(path, t);
}

}  // namespace

void verify_checkpoint(const std::filesystem::path& path, const DemCase& c, const Layer& layer,
                       const PenetrateOptions& opt) {
  System sys(system_config(c, 1), material_model(c), particles_from_layer(layer, c.particles.density));
  PenetrateState st;
  (void)read_checkpoint(path, penetrate_fingerprint(c, layer, opt.stop_depth.value_or(c.cone.final_depth())),
                        allowed_changes(opt.allow_change), sys, st);
}

PenetrateResult penetrate(const DemCase& c, const Layer& layer, const RunControl& ctl,
                          const PenetrateOptions& opt) {
  const auto t0 = Clock::now();
  if (std::abs(layer.width_x - c.box.width_x) > 1e-9 || std::abs(layer.width_y - c.box.width_y) > 1e-9)
    throw InputError("layer box " + format_number(layer.width_x * 1e3) + " x " +
                     format_number(layer.width_y * 1e3) + " mm differs from the case's box.width_x/y " +
                     format_number(c.box.width_x * 1e3) + " x " + format_number(c.box.width_y * 1e3) + " mm");
  const std::vector<std::string> allowed = allowed_changes(opt.allow_change);
  if (!allowed.empty() && !opt.resume_dir) throw InputError("--allow-change applies to a resumed run: add --resume DIR");
  const ContactModel model = material_model(c);
  System sys(system_config(c, ctl.threads), model, particles_from_layer(layer, c.particles.density));
  PenetrateState st;
  const double dt = c.run.timestep;
  const double stop = opt.stop_depth.value_or(c.cone.final_depth());
  const double travel_per_step = c.cone.speed * dt;
  const Fingerprint fp = penetrate_fingerprint(c, layer, stop);
  auto steps_to = [&](double depth) {  // the step that takes the tip to `depth`
    return st.relax_steps + static_cast<std::int64_t>(std::ceil((c.cone.gap + depth) / travel_per_step - 1e-9));
  };
  ConeGeometry geom{c.cone.half_angle, c.cone.radius, c.cone.shaft_length};
  if (opt.resume_dir) {
    const std::filesystem::path ckin = *opt.resume_dir / "checkpoint.bin";
    for (const auto& ch : read_checkpoint(ckin, fp, allowed, sys, st)) {
      // only the stop depth may differ: the steps done stay, the end moves
      const std::int64_t total = steps_to(stop);
      if (total < st.done)
        throw InputError(ckin.string() + ": --allow-change stop_depth: the run has passed the new stop depth " +
                         format_number(stop * 1e3) + " mm (" + std::to_string(st.done) + " of its steps done, the new end is step " +
                         std::to_string(total) + ")");
      st.total_steps = total;
      st.changes += ch.key + "\t" + ch.was + "\t" + ch.now + "\n";
    }
  } else {
    st.free_surface = layer_stats(sys.particles(), c.box.width_x, c.box.width_y).free_surface;
    st.relax_steps = std::llround(c.cone.relax_time / dt);
    st.total_steps = steps_to(stop);
    st.row_steps = std::max<std::int64_t>(1, std::llround(c.run.force_interval / travel_per_step));
  }
  if (!opt.allow_floor_contact) require_tip_above_floor(stop, sys.particles(), st.free_surface);
  const auto ck_steps = steps_between(c.run.checkpoint_interval, dt);
  const auto vtk_steps = steps_between(c.run.vtk_interval, dt);
  std::optional<FrameSeries> frames;
  if (c.run.vtk_interval > 0.0)
    frames.emplace(ctl.out_dir, opt.particle_output, dt, vtk_steps, st.done,
                   VtkFrame{0.5 * c.box.width_x, 0.5 * c.box.width_y, st.free_surface,
                            "penetration: y = 0 on the undisturbed free surface, the cone axis at x = z = 0"},
                   c.box.width_x, c.box.width_y, c.box.height);
  const std::filesystem::path ck = ctl.out_dir / "checkpoint.bin";
  const Vec3 start_tip{0.5 * c.box.width_x, 0.5 * c.box.width_y, st.free_surface + c.cone.gap};
  // A grain in the cone's start position would be hit by the whole overlap at once: refused
  // now (the layer as read), and again when the cone is placed after the relaxation.
  const auto require_clear_start = [&](const char* when) {
    require_clear_cone_start(sys.particles(), geom, start_tip, c.box.width_x, c.box.width_y,
                             c.cone.gap, st.free_surface, c.source.string(), when);
  };
  if (!sys.cone()) require_clear_start("at the start");
  PenetrateResult res;
  res.free_surface = st.free_surface;
  Reporter rep(ctl, "penetrate", st.total_steps, st.done);
  const std::int64_t first = st.done;
  const auto loop_t0 = Clock::now();
  while (st.done < st.total_steps) {
    if (st.done == st.relax_steps && !sys.cone()) {
      ConeState cs;
      cs.geometry = geom;
      cs.tip = start_tip;
      cs.velocity = {0.0, 0.0, -c.cone.speed};
      require_clear_start("after the layer's relaxation");
      sys.set_cone(cs);
      sys.compute_forces();
    }
    // Snapshots (--snapshot-depths): the step that reaches a depth records its contacts.
    const double depth_now = sys.cone() ? st.free_surface - sys.cone()->tip.z : -stop;
    const std::vector<double> snaps = sys.cone() ? snapshots_due(opt.snapshot_depths, depth_now, depth_now + travel_per_step)
                                                 : std::vector<double>{};
    const bool frame_due = frames && (st.done + 1) % vtk_steps == 0;  // coordination numbers
    sys.set_record_contacts(!snaps.empty() || frame_due);
    sys.step();
    ++st.done;
    for (const double d : snaps)
      write_snapshot(ctl.out_dir / snapshot_file_name(d),
                     make_snapshot(sys, c, st.free_surface, st.free_surface - sys.cone()->tip.z));
    if (sys.cone()) {
      const auto& cs = *sys.cone();
      st.sum_fx += cs.force.x; st.sum_fy += cs.force.y; st.sum_fz += cs.force.z;
      ++st.samples;
      const std::int64_t moved = st.done - st.relax_steps;
      if (moved % st.row_steps == 0) {
        const double inv = 1.0 / static_cast<double>(st.samples);
        st.rows.push_back({st.free_surface - cs.tip.z, st.sum_fz * inv, st.sum_fx * inv,
                           st.sum_fy * inv, static_cast<double>(moved) * dt});
        st.sum_fx = st.sum_fy = st.sum_fz = 0.0;
        st.samples = 0;
      }
    }
    if (frame_due) {
      std::optional<std::pair<ConeGeometry, Vec3>> cone;
      if (sys.cone()) cone.emplace(geom, sys.cone()->tip);
      frames->write(sys.particles(), sys.contacts(), st.done, cone);
    }
    const bool stop_now = ctl.stop_requested && ctl.stop_requested();
    if (st.done % ck_steps == 0 || stop_now) {
      write_checkpoint(ck, fp, sys, st);
      write_rows(ctl.out_dir / "force_depth.csv", st.rows);
    }
    if (stop_now) { res.interrupted = true; break; }
    rep.tick(st.done, sys.particles().size());
  }
  const double loop_s = seconds_since(loop_t0);
  if (!res.interrupted) rep.tick(st.done, sys.particles().size(), true);  // the last report: 100 %
  res.rows = st.rows;
  if (!res.interrupted) {
    write_checkpoint(ck, fp, sys, st);
    // the last row: the samples since the previous row, at the stop depth
    if (st.samples > 0 && sys.cone()) {
      const double inv = 1.0 / static_cast<double>(st.samples);
      res.rows.push_back({st.free_surface - sys.cone()->tip.z, st.sum_fz * inv, st.sum_fx * inv,
                          st.sum_fy * inv, static_cast<double>(st.done - st.relax_steps) * dt});
    }
  }
  write_rows(ctl.out_dir / "force_depth.csv", res.rows);
  res.steps = st.done;
  res.wall_seconds = seconds_since(t0);
  res.particles = sys.particles().size();
  res.memory_bytes = sys.memory_bytes();
  res.particle_steps_per_second =
      loop_s > 0.0 ? static_cast<double>(st.done - first) * static_cast<double>(res.particles) / loop_s : 0.0;
  res.summary = {{"version", kVersion},
                 {"citations", citations_json(model.citations())},
                 {"command", "dem penetrate"},
                 {"case", case_json(c, model)},
                 {"input_units", input_units_json()},
                 {"threads", ctl.threads},
                 {"particles", res.particles},
                 {"free_surface_m", st.free_surface},
                 {"stop_depth_m", stop},
                 {"changed_on_resume", change_log_json(st.changes)},
                 {"steps_done", st.done},
                 {"steps_total", st.total_steps},
                 {"steps_this_run", st.done - first},
                 {"interrupted", res.interrupted},
                 {"resumed", opt.resume_dir.has_value()},
                 {"wall_s", res.wall_seconds},
                 {"loop_s", loop_s},
                 {"particle_steps_per_s", res.particle_steps_per_second},
                 {"memory_bytes", res.memory_bytes},
                 {"memory_bytes_per_particle",
                  res.particles ? static_cast<double>(res.memory_bytes) / static_cast<double>(res.particles) : 0.0},
                 {"neighbour_rebuilds", sys.rebuilds()},
                 {"rows", res.rows.size()},
                 {"final_F_z_N", res.rows.empty() ? 0.0 : res.rows.back().fz},
                 {"final_depth_m", res.rows.empty() ? 0.0 : res.rows.back().depth},
                 {"warnings", c.warnings}};
  if (!opt.layer_source.is_null()) res.summary["layer"] = opt.layer_source;
  write_file_atomic(ctl.out_dir / "summary.json", res.summary.dump(2) + "\n");
  return res;
}

std::string progress_text(const Progress& p) {
  char buf[256];
  const std::string detail = p.detail.empty() ? "" : ", " + p.detail;
  if (p.total > 0) {
    const double pct = 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total);
    std::snprintf(buf, sizeof buf, "%s: %.1f %% (%lld/%lld steps), %.0f steps/s, %zu particles, ETA ",
                  p.phase.c_str(), pct, static_cast<long long>(p.done), static_cast<long long>(p.total),
                  p.steps_per_second, p.particles);
    return buf + format_duration(p.eta_seconds) + detail;
  }
  // settling and pouring: the end is a rest criterion, not a step count
  std::snprintf(buf, sizeof buf, "%s: step %lld, %.0f steps/s, %zu particles", p.phase.c_str(),
                static_cast<long long>(p.done), p.steps_per_second, p.particles);
  return buf + detail;
}

}  // namespace granpen::dem
