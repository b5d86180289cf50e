#include "dem/snapshot.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/hash.hpp"
#include "core/schema.hpp"
#include "dem/case.hpp"
#include "dem/system.hpp"

namespace granpen::dem {
namespace {

constexpr char kMagic[] = "GRANPEN-DEM-SNAPSHOT";  // written without its terminating NUL
constexpr std::size_t kMagicSize = sizeof(kMagic) - 1;
// Longest material name accepted on reading (a corrupted length is refused, not allocated).
constexpr std::uint64_t kMaxNameBytes = 4096;
constexpr std::size_t kParticleBytes = sizeof(std::int64_t) + 8 * sizeof(double);
constexpr std::size_t kContactBytes = 2 * sizeof(std::uint32_t) + 6 * sizeof(double);


class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char buf[sizeof(T)];
    std::memcpy(buf, &v, sizeof(T));
    out_.append(buf, sizeof(T));
  }
  void put_vec(const Vec3& v) { put(v.x); put(v.y); put(v.z); }
  void put_bytes(std::string_view s) { out_.append(s); }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::string where) : in_(bytes), where_(std::move(where)) {}
  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, in_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  double get_finite(const char* what) {
    const double v = get<double>(what);
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }
  Vec3 get_vec(const char* what) {
    const double a = get_finite(what), b = get_finite(what), c = get_finite(what);
    return {a, b, c};
  }
  std::string_view get_bytes(std::size_t n, const char* what) {
    need(n, what);
    const std::string_view s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  /// A count of records of `record_bytes` each: refused if they cannot fit in what is left.
  std::size_t get_count(std::size_t record_bytes, const char* what) {
    const auto n = get<std::uint64_t>(what);
    if (n > (in_.size() - pos_) / record_bytes)
      fail(std::string(what) + " " + std::to_string(n) + " does not fit in the " +
           std::to_string(in_.size() - pos_) + " bytes left (truncated or corrupted)");
    return static_cast<std::size_t>(n);
  }
  [[noreturn]] void fail(const std::string& msg) const {
    throw FileError(where_ + ": snapshot " + msg + " (at byte " + std::to_string(pos_) + ")");
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (in_.size() - pos_ < n) fail(std::string("is truncated: no room for ") + what);
  }
  std::string_view in_;
  std::size_t pos_ = 0;
  std::string where_;
};

}  // namespace

Snapshot make_snapshot(const System& sys, const DemCase& c, double free_surface, double depth) {
  Snapshot s;
  const Particles& p = sys.particles();
  s.time = sys.time();
  s.depth = depth;
  s.free_surface = free_surface;
  s.width_x = sys.config().width_x;
  s.width_y = sys.config().width_y;
  s.gravity = sys.config().gravity;
  if (sys.cone()) {
    const ConeState& cs = *sys.cone();
    s.has_cone = true;
    s.cone = cs.geometry;
    s.tip = cs.tip;
    s.cone_velocity = cs.velocity;
    s.cone_force = cs.force;
  }
  s.material = c.material.name;
  s.friction_angle = c.material.friction_angle;
  s.packing_fraction = c.material.packing_fraction;
  s.grain_density = c.particles.density;
  s.friction_cone = c.contact.friction_cone;
  s.cohesion = c.contact.cohesion;
  s.id = p.id;
  s.x = p.x; s.y = p.y; s.z = p.z;
  s.vx = p.vx; s.vy = p.vy; s.vz = p.vz;
  s.radius = p.radius;
  s.mass = p.mass;
  s.contacts.reserve(sys.contacts().size());
  for (const ContactRecord& r : sys.contacts()) s.contacts.push_back({r.i, r.j, r.force_on_i, r.point});
  return s;
}

std::string encode_snapshot(const Snapshot& s) {
  Writer w;
  w.put_bytes(std::string_view(kMagic, kMagicSize));
  w.put(kSnapshotVersion);
  for (const double v : {s.time, s.depth, s.free_surface, s.width_x, s.width_y, s.gravity})
    w.put(v);
  w.put(static_cast<std::uint8_t>(s.has_cone ? 1 : 0));
  for (const double v : {s.cone.half_angle, s.cone.radius, s.cone.shaft_length}) w.put(v);
  w.put_vec(s.tip);
  w.put_vec(s.cone_velocity);
  w.put_vec(s.cone_force);
  w.put(static_cast<std::uint64_t>(s.material.size()));
  w.put_bytes(s.material);
  for (const double v : {s.friction_angle, s.packing_fraction, s.grain_density, s.friction_cone, s.cohesion})
    w.put(v);
  const std::size_t n = s.size();
  for (const auto* v : {&s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.radius, &s.mass})
    if (v->size() != n) throw ComputeError("snapshot: particle arrays of different lengths");
  if (s.id.size() != n) throw ComputeError("snapshot: particle arrays of different lengths");
  w.put(static_cast<std::uint64_t>(n));
  for (std::size_t k = 0; k < n; ++k) {
    w.put(s.id[k]);
    for (const double v : {s.x[k], s.y[k], s.z[k], s.vx[k], s.vy[k], s.vz[k], s.radius[k], s.mass[k]})
      w.put(v);
  }
  w.put(static_cast<std::uint64_t>(s.contacts.size()));
  for (const SnapshotContact& ct : s.contacts) {
    w.put(ct.i);
    w.put(ct.j);
    w.put_vec(ct.force_on_i);
    w.put_vec(ct.point);
  }
  w.put(fnv1a64(w.str()));
  return std::move(w.str());
}

Snapshot decode_snapshot(std::string_view bytes, const std::string& where) {
  Reader r(bytes, where);
  if (bytes.size() < kMagicSize + sizeof(std::uint32_t) + sizeof(std::uint64_t) ||
      bytes.substr(0, kMagicSize) != std::string_view(kMagic, kMagicSize))
    throw FileError(where + ": not a granpen DEM snapshot (no \"" + std::string(kMagic) + "\" header)");
  // The checksum covers every byte before it: truncation and corruption are refused first.
  const std::string_view body = bytes.substr(0, bytes.size() - sizeof(std::uint64_t));
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + body.size(), sizeof(stored));
  r.get_bytes(kMagicSize, "magic");
  const auto version = r.get<std::uint32_t>("version");
  if (version != kSnapshotVersion)
    throw FileError(where + ": snapshot version " + std::to_string(version) + " is not the supported " +
                    std::to_string(kSnapshotVersion) + " (written by another granpen?)");
  if (stored != fnv1a64(body))
    throw FileError(where + ": snapshot is truncated or corrupted (checksum mismatch)");
  Snapshot s;
  s.time = r.get_finite("time");
  s.depth = r.get_finite("depth");
  s.free_surface = r.get_finite("free surface");
  s.width_x = r.get_finite("box width x");
  s.width_y = r.get_finite("box width y");
  s.gravity = r.get_finite("gravity");
  if (!(s.width_x > 0.0 && s.width_y > 0.0)) r.fail("box widths must be > 0");
  const auto has_cone = r.get<std::uint8_t>("cone flag");
  if (has_cone > 1) r.fail("cone flag " + std::to_string(has_cone) + " must be 0 or 1");
  s.has_cone = has_cone == 1;
  s.cone.half_angle = r.get_finite("cone half-angle");
  s.cone.radius = r.get_finite("cone radius");
  s.cone.shaft_length = r.get_finite("cone shaft length");
  s.tip = r.get_vec("cone tip");
  s.cone_velocity = r.get_vec("cone velocity");
  s.cone_force = r.get_vec("cone force");
  const auto name_bytes = r.get<std::uint64_t>("material name length");
  if (name_bytes > kMaxNameBytes)
    r.fail("material name length " + std::to_string(name_bytes) + " exceeds " + std::to_string(kMaxNameBytes));
  s.material = std::string(r.get_bytes(static_cast<std::size_t>(name_bytes), "material name"));
  s.friction_angle = r.get_finite("friction angle");
  s.packing_fraction = r.get_finite("packing fraction");
  s.grain_density = r.get_finite("grain density");
  s.friction_cone = r.get_finite("cone friction");
  s.cohesion = r.get_finite("cohesion");
  const std::size_t n = r.get_count(kParticleBytes, "particle count");
  for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.radius, &s.mass}) v->resize(n);
  s.id.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    s.id[k] = r.get<std::int64_t>("particle id");
    for (auto* v : {&s.x, &s.y, &s.z, &s.vx, &s.vy, &s.vz, &s.radius, &s.mass})
      (*v)[k] = r.get_finite("particle value");
    if (!(s.radius[k] > 0.0 && s.mass[k] > 0.0))
      r.fail("particle " + std::to_string(k) + " has a radius or mass <= 0");
  }
  const std::size_t nc = r.get_count(kContactBytes, "contact count");
  s.contacts.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    SnapshotContact& ct = s.contacts[k];
    ct.i = r.get<std::uint32_t>("contact i");
    ct.j = r.get<std::uint32_t>("contact j");
    ct.force_on_i = r.get_vec("contact force");
    ct.point = r.get_vec("contact point");
    const bool wall = ct.j == SnapshotContact::kFloor || ct.j == SnapshotContact::kCone;
    if (ct.i >= n || (!wall && (ct.j >= n || ct.j == ct.i)))
      r.fail("contact " + std::to_string(k) + " names particles " + std::to_string(ct.i) + ", " +
             std::to_string(ct.j) + " of " + std::to_string(n));
  }
  if (r.get<std::uint64_t>("checksum") != stored) r.fail("has bytes after its checksum");
  return s;
}

void write_snapshot(const std::filesystem::path& path, const Snapshot& s) {
  write_file_atomic(path, encode_snapshot(s));
}

Snapshot read_snapshot(const std::filesystem::path& path) {
  return decode_snapshot(read_input_bytes(path, kMaxDataInputBytes, "snapshot"), path.string());
}

std::string snapshot_file_name(double depth) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(3);
  os << "snapshot_" << depth * 1e3 << "mm.bin";
  return os.str();
}

std::vector<double> snapshots_due(const std::vector<double>& depths, double before, double after) {
  constexpr double kRoundOff = 1e-6;  // of the step's travel
  const double tol = kRoundOff * std::abs(after - before);
  std::vector<double> due;
  for (const double d : depths)
    if (d > before + tol && d <= after + tol) due.push_back(d);
  return due;
}

std::vector<double> parse_snapshot_depths(std::string_view text, double max_depth) {
  const ParamSpec spec{"snapshot_depths", "snapshot depth", Dimension::kLength, "mm",
                       Range::open_closed(0.0, max_depth), std::nullopt,
                       "tip depth below the free surface at which a snapshot is written"};
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    std::string_view item = text.substr(pos, comma - pos);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item.empty()) throw InputError("--snapshot-depths '" + std::string(text) + "': empty entry");
    out.push_back(spec.parse(item));
    pos = comma + 1;
  }
  return out;
}

}  // namespace granpen::dem
