#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <omp.h>

#include "core/error.hpp"
#include "dem/tangential.hpp"

namespace granpen::dem {
namespace {

// The rolling torque of one contact (Jiang, Eq. 5, LIGGGHTS epsd3 or cdt), with its spring
// history hr[0..2] loaded and stored (cdt: none); shared by particle-particle and particle-wall
// contacts. `inertia` is only used by epsd3.
template <RollingModel R>
inline Vec3 rolling_torque(double* hr, const Vec3& wr, const Vec3& nrm, const ContactModel& m,
                           double r_eff, double kn, double gn, double inertia, double fn,
                           double dt) {
  if constexpr (R == RollingModel::kCdt) {  // no history: hr is not touched
    (void)hr; (void)nrm; (void)kn; (void)gn; (void)inertia; (void)dt;
    return cdt_rolling_torque(wr, m.epsd3.mu_r, r_eff, fn);
  } else {
    Vec3 th{hr[0], hr[1], hr[2]};
    bool lim = false;
    Vec3 mr;
    if constexpr (R == RollingModel::kJiang) {
      mr = jiang_rolling_torque(th, wr, nrm, m.chi, r_eff, kn, gn, fn, dt, lim);
    } else {
      mr = epsd3_rolling_torque(th, wr, nrm, m.epsd3, r_eff, kn, inertia, fn, dt, lim);
    }
    hr[0] = th.x; hr[1] = th.y; hr[2] = th.z;
    return mr;
  }
}

constexpr double kInertiaFactor = 0.4;  // I = 2/5 m r^2 (solid sphere)
constexpr double kMaxSpeed = 20.0;      // [m/s] a grain faster than this is a blow-up
constexpr int kForceComponents = 6;     // fx fy fz tx ty tz per pair slot and per row sum

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::string& out, const std::vector<T>& v) {
  put(out, static_cast<std::uint64_t>(v.size()));
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}
template <class T>
T get(const std::string& in, std::size_t& pos) {
  if (pos + sizeof(T) > in.size()) throw FileError("checkpoint is truncated");
  T v;
  std::memcpy(&v, in.data() + pos, sizeof(T));
  pos += sizeof(T);
  return v;
}
template <class T>
void get_vec(const std::string& in, std::size_t& pos, std::vector<T>& v) {
  const auto n = get<std::uint64_t>(in, pos);
  // n * sizeof(T) could wrap for a corrupted count: compare by division.
  if (n > (in.size() - pos) / sizeof(T)) throw FileError("checkpoint is truncated");
  v.resize(n);
  if (n != 0) std::memcpy(v.data(), in.data() + pos, n * sizeof(T));  // data() may be null if empty
  pos += n * sizeof(T);
}

inline double wrap_delta(double d, double len) {
  if (d > 0.5 * len) return d - len;
  if (d < -0.5 * len) return d + len;
  return d;
}

}  // namespace

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass})
    v->resize(n, 0.0);
  id.resize(n, 0);
}

void Particles::add(std::int64_t pid, double r, double m, const Vec3& pos) {
  resize(size() + 1);
  const std::size_t i = size() - 1;
  x[i] = pos.x; y[i] = pos.y; z[i] = pos.z;
  radius[i] = r; mass[i] = m; id[i] = pid;
}

System::System(const SystemConfig& config, const ContactModel& model, Particles particles)
    : cfg_(config), model_(model), p_(std::move(particles)) {
  if (cfg_.threads < 1) cfg_.threads = 1;
  const std::size_t n = p_.size();
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / (kInertiaFactor * p_.mass[i] * p_.radius[i] * p_.radius[i]);
    p_.x[i] -= cfg_.width_x * std::floor(p_.x[i] / cfg_.width_x);
    p_.y[i] -= cfg_.width_y * std::floor(p_.y[i] / cfg_.width_y);
  }
  x0_ = p_.x; y0_ = p_.y; z0_ = p_.z;
  floor_hist_.assign(n * static_cast<std::size_t>(model_.wall_stride), 0.0);
  cone_hist_.assign(n * static_cast<std::size_t>(model_.wall_stride), 0.0);
  nbr_start_.assign(n + 1, 0);
  compute_forces();
}

void System::set_model(const ContactModel& model) {
  const bool same_layout = model.stride == model_.stride && model.wall_stride == model_.wall_stride &&
                           model.off_rolling == model_.off_rolling &&
                           model.off_twisting == model_.off_twisting && model.off_bond == model_.off_bond;
  model_ = model;
  if (!same_layout) {
    hist_.assign(nbr_j_.size() * static_cast<std::size_t>(model_.stride), 0.0);
    floor_hist_.assign(p_.size() * static_cast<std::size_t>(model_.wall_stride), 0.0);
    cone_hist_.assign(p_.size() * static_cast<std::size_t>(model_.wall_stride), 0.0);
  }
  force_rebuild_ = true;  // the cutoff may change (bond reach)
}

void System::add_particles(const Particles& more, bool fixed) {
  const std::size_t n0 = p_.size(), k = more.size();
  if (k == 0) return;
  auto append = [](auto& dst, const auto& src) { dst.insert(dst.end(), src.begin(), src.end()); };
  append(p_.x, more.x); append(p_.y, more.y); append(p_.z, more.z);
  append(p_.vx, more.vx); append(p_.vy, more.vy); append(p_.vz, more.vz);
  append(p_.wx, more.wx); append(p_.wy, more.wy); append(p_.wz, more.wz);
  append(p_.radius, more.radius); append(p_.mass, more.mass); append(p_.id, more.id);
  const std::size_t n = n0 + k;
  for (auto* v : {&p_.fx, &p_.fy, &p_.tx, &p_.ty, &p_.tz}) v->resize(n, 0.0);
  p_.fz.resize(n);
  inv_mass_.resize(n);
  inv_inertia_.resize(n);
  for (std::size_t i = n0; i < n; ++i) {
    p_.fz[i] = -p_.mass[i] * cfg_.gravity;
    inv_mass_[i] = 1.0 / p_.mass[i];
    inv_inertia_[i] = 1.0 / (kInertiaFactor * p_.mass[i] * p_.radius[i] * p_.radius[i]);
    p_.x[i] -= cfg_.width_x * std::floor(p_.x[i] / cfg_.width_x);
    p_.y[i] -= cfg_.width_y * std::floor(p_.y[i] / cfg_.width_y);
    if (fixed) {
      inv_mass_[i] = inv_inertia_[i] = 0.0;
      p_.vx[i] = p_.vy[i] = p_.vz[i] = p_.wx[i] = p_.wy[i] = p_.wz[i] = 0.0;
    }
  }
  x0_.resize(n); y0_.resize(n); z0_.resize(n);
  for (std::size_t i = n0; i < n; ++i) { x0_[i] = p_.x[i]; y0_[i] = p_.y[i]; z0_[i] = p_.z[i]; }
  floor_hist_.resize(n * static_cast<std::size_t>(model_.wall_stride), 0.0);
  cone_hist_.resize(n * static_cast<std::size_t>(model_.wall_stride), 0.0);
  nbr_start_.resize(n + 1, nbr_start_.empty() ? 0U : nbr_start_.back());  // no rows yet
  force_rebuild_ = true;
}

double System::cutoff(double ri, double rj) const {
  const double reach = model_.cohesive ? model_.bond.range * (ri + rj) : 0.0;
  return ri + rj + reach + cfg_.skin;
}

bool System::needs_rebuild() const {
  if (force_rebuild_) return true;
  const double lim2 = 0.25 * cfg_.skin * cfg_.skin;
  const std::size_t n = p_.size();
  bool need = false;
#pragma omp parallel for num_threads(cfg_.threads) reduction(|| : need) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = wrap_delta(p_.x[i] - x0_[i], cfg_.width_x);
    const double dy = wrap_delta(p_.y[i] - y0_[i], cfg_.width_y);
    const double dz = p_.z[i] - z0_[i];
    need = need || (dx * dx + dy * dy + dz * dz > lim2);
  }
  return need;
}

void System::rebuild() {
  const std::size_t n = p_.size();
  ++rebuilds_;
  force_rebuild_ = false;
  if (n == 0) {
    nbr_start_.assign(1, 0);
    nbr_j_.clear();
    hist_.clear();
    pair_c_.clear();
    return;
  }
  // ---- cell grid -----------------------------------------------------------------------
  const double rmax = *std::max_element(p_.radius.begin(), p_.radius.end());
  const double cell = cutoff(rmax, rmax);
  const auto nx = static_cast<std::size_t>(std::floor(cfg_.width_x / cell));
  const auto ny = static_cast<std::size_t>(std::floor(cfg_.width_y / cell));
  if (nx < 3 || ny < 3)
    throw InputError("periodic box " + format_number(cfg_.width_x * 1e3) + " x " +
                     format_number(cfg_.width_y * 1e3) + " mm is narrower than 3 neighbour cells of " +
                     format_number(cell * 1e3) + " mm");
  const double cx = cfg_.width_x / static_cast<double>(nx);
  const double cy = cfg_.width_y / static_cast<double>(ny);
  const auto [zmin_it, zmax_it] = std::minmax_element(p_.z.begin(), p_.z.end());
  const double zmin = *zmin_it;
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(p_.x[i] + p_.y[i] + p_.z[i])) diverged(i, "non-finite position");
  // A state whose grains span more than 2^26 cells (a grain kilometres away from the layer) is
  // refused with the divergence message; the size of the grid is bounded below.
  const double zcells = std::floor((*zmax_it - zmin) / cell) + 1.0;
  constexpr double kMaxCells = 1u << 26;
  if (!(zcells * static_cast<double>(nx * ny) <= kMaxCells))
    throw ComputeError("grains span z = " + format_number(zmin * 1e3) + " ... " +
                       format_number(*zmax_it * 1e3) + " mm, more than " + format_number(kMaxCells) +
                       " neighbour cells of " + format_number(cell * 1e3) +
                       " mm: a grain has left the layer (diverged run or corrupted state)");
  // The allocated grid is also bounded by the grain count (2^16 + 32 n cells; a dense layer needs
  // under n): grains above its top layer are clamped into that layer. The list stays exact:
  // a grain's neighbours within the cut-off (one cell) lie in its own or the next layer, and
  // every layer above the top one maps onto it. Only a state with many grains far above the
  // layer (a corrupted checkpoint, a diverging run) pays for it, with crowded top cells
  // instead of an allocation of up to 2^26 cells on every rebuild.
  const double cap_layers =
      std::floor((65536.0 + 32.0 * static_cast<double>(n)) / static_cast<double>(nx * ny));
  const auto nz = static_cast<std::size_t>(std::min(zcells, std::max(cap_layers, 1.0)));
  const std::size_t ncell = nx * ny * nz;
  std::vector<std::uint32_t> cell_of(n);
  auto clampi = [](double v, std::size_t m) {  // clamped as a double: no out-of-range conversion
    return static_cast<std::size_t>(std::clamp(std::floor(v), 0.0, static_cast<double>(m) - 1.0));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ix = clampi(p_.x[i] / cx, nx), iy = clampi(p_.y[i] / cy, ny),
                      iz = clampi((p_.z[i] - zmin) / cell, nz);
    cell_of[i] = static_cast<std::uint32_t>((iz * ny + iy) * nx + ix);
  }
  // ---- sort by (cell, id): counting sort, then by id inside each cell --------------------
  std::vector<std::uint32_t> cell_start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  std::vector<std::uint32_t> perm(n);  // perm[new] = old
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) perm[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    for (std::size_t c = 0; c < ncell; ++c)
      std::sort(perm.begin() + cell_start[c], perm.begin() + cell_start[c + 1],
                [this](std::uint32_t a, std::uint32_t b) { return p_.id[a] < p_.id[b]; });
  }
  std::vector<std::uint32_t> inv(n);
  for (std::size_t k = 0; k < n; ++k) inv[perm[k]] = static_cast<std::uint32_t>(k);

  // ---- remember the non-zero pair histories under the new indices ------------------------
  const auto stride = static_cast<std::size_t>(model_.stride);
  struct Carried {
    std::uint64_t key;
    std::uint32_t slot;
    bool flip;
  };
  std::vector<Carried> carried;
  for (std::size_t io = 0; io + 1 < nbr_start_.size(); ++io)
    for (std::uint32_t k = nbr_start_[io]; k < nbr_start_[io + 1]; ++k) {
      const double* h = &hist_[k * stride];
      bool nonzero = false;
      for (std::size_t s = 0; s < stride; ++s) nonzero = nonzero || h[s] != 0.0;
      if (!nonzero) continue;
      std::uint64_t a = inv[io], b = inv[nbr_j_[k]];
      const bool flip = a > b;
      if (flip) std::swap(a, b);
      carried.push_back({(a << 32) | b, k, flip});
    }
  std::sort(carried.begin(), carried.end(),
            [](const Carried& l, const Carried& r) { return l.key < r.key; });

  // ---- permute the particle arrays ---------------------------------------------------------
  auto permute = [&perm, n](auto& v, std::size_t per) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    std::vector<T> out(v.size());
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t s = 0; s < per; ++s) out[k * per + s] = v[perm[k] * per + s];
    v.swap(out);
  };
  for (auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                  &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &inv_mass_,
                  &inv_inertia_})
    permute(*v, 1);
  permute(p_.id, 1);
  permute(floor_hist_, static_cast<std::size_t>(model_.wall_stride));
  permute(cone_hist_, static_cast<std::size_t>(model_.wall_stride));
  {
    std::vector<std::uint32_t> c2(n);
    for (std::size_t k = 0; k < n; ++k) c2[k] = cell_of[perm[k]];
    cell_of.swap(c2);
  }

  // ---- half neighbour list, two passes (count, fill) ---------------------------------------
  const double lx = cfg_.width_x, ly = cfg_.width_y;
  auto for_neighbours = [&](std::size_t i, auto&& visit) {
    const std::size_t c = cell_of[i];
    const std::size_t ix = c % nx, iy = (c / nx) % ny, iz = c / (nx * ny);
    for (int dz = -1; dz <= 1; ++dz) {
      const auto jz = static_cast<std::ptrdiff_t>(iz) + dz;
      if (jz < 0 || jz >= static_cast<std::ptrdiff_t>(nz)) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const std::size_t jy = (iy + ny + static_cast<std::size_t>(dy + 1) - 1) % ny;
        for (int dx = -1; dx <= 1; ++dx) {
          const std::size_t jx = (ix + nx + static_cast<std::size_t>(dx + 1) - 1) % nx;
          const std::size_t cc = (static_cast<std::size_t>(jz) * ny + jy) * nx + jx;
          for (std::uint32_t j = cell_start[cc]; j < cell_start[cc + 1]; ++j) {
            if (j <= i) continue;
            const double ddx = wrap_delta(p_.x[i] - p_.x[j], lx);
            const double ddy = wrap_delta(p_.y[i] - p_.y[j], ly);
            const double ddz = p_.z[i] - p_.z[j];
            const double rc = cutoff(p_.radius[i], p_.radius[j]);
            if (ddx * ddx + ddy * ddy + ddz * ddz < rc * rc) visit(j);
          }
        }
      }
    }
  };
  std::vector<std::uint32_t> count(n + 1, 0);
#pragma omp parallel for num_threads(cfg_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    for_neighbours(i, [&c](std::uint32_t) { ++c; });
    count[i + 1] = c;
  }
  std::partial_sum(count.begin(), count.end(), count.begin());
  nbr_start_.swap(count);
  nbr_j_.assign(nbr_start_[n], 0);
#pragma omp parallel for num_threads(cfg_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = nbr_start_[i];
    for_neighbours(i, [&](std::uint32_t j) { nbr_j_[k++] = j; });
    std::sort(nbr_j_.begin() + nbr_start_[i], nbr_j_.begin() + nbr_start_[i + 1]);
  }
  // ---- carry the histories over -------------------------------------------------------------
  std::vector<double> h(nbr_j_.size() * stride, 0.0);
  std::size_t c = 0;
  for (std::size_t i = 0; i < n && c < carried.size(); ++i)
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1] && c < carried.size(); ++k) {
      const std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) | nbr_j_[k];
      while (c < carried.size() && carried[c].key < key) ++c;
      if (c < carried.size() && carried[c].key == key) {
        const double* src = &hist_[carried[c].slot * stride];
        double* dst = &h[k * stride];
        const double sign = carried[c].flip ? -1.0 : 1.0;
        for (std::size_t s = 0; s < stride; ++s) dst[s] = src[s];
        // vector histories change sign with the pair's orientation; twisting and bond do not
        for (int s = 0; s < kTangentialHistory; ++s) dst[s] *= sign;
        if (model_.off_rolling >= 0)
          for (int s = 0; s < 3; ++s) dst[model_.off_rolling + s] *= sign;
        ++c;
      }
    }
  hist_.swap(h);
  x0_ = p_.x; y0_ = p_.y; z0_ = p_.z;
  fill_pair_constants();
}

void System::fill_pair_constants() {
  // Pair constants and (index_pairs) the thread ownership of the current list. Fresh
  // vectors, not resize(): growing by resize() doubles the capacity (memory per grain).
  std::vector<PairConstants> out(nbr_j_.size());
  const std::size_t n = p_.size();
  const double* rad = p_.radius.data();
  const double* mass = p_.mass.data();
#pragma omp parallel for num_threads(cfg_.threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double ri = rad[i], mi = mass[i];
    const double ii = (kInertiaFactor + 1.0) * mi * ri * ri;  // I + m r^2 of a solid sphere
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
      const std::uint32_t j = nbr_j_[k];
      const double rj = rad[j], mj = mass[j];
      const double ij = (kInertiaFactor + 1.0) * mj * rj * rj;
      out[k] = {ri * rj / (ri + rj), mi * mj / (mi + mj), ii * ij / (ii + ij)};
    }
  }
  pair_c_.swap(out);
  index_pairs();
}

std::size_t System::row_begin(std::size_t part) const {
  // Rows split so that every thread gets the same number of listed pairs (the rows are
  // contiguous and in order: thread order is row order).
  const std::size_t n = p_.size(), nt = static_cast<std::size_t>(cfg_.threads);
  if (part == 0) return 0;
  if (part >= nt) return n;
  const std::size_t target = static_cast<std::size_t>(nbr_start_[n]) * part / nt;
  return static_cast<std::size_t>(std::lower_bound(nbr_start_.begin(), nbr_start_.begin() + static_cast<std::ptrdiff_t>(n),
                                                   target) - nbr_start_.begin());
}

void System::index_pairs() {
  // Which thread's pair pass owns each row, which particles receive contributions from the
  // rows of more than one thread ("mixed"), the slots of the pairs whose second particle is
  // mixed and, for each mixed particle, its slots in ascending list order (row order).
  const std::size_t n = p_.size(), nt = static_cast<std::size_t>(cfg_.threads);
  std::vector<std::uint32_t> owner(n, 0);
  for (std::size_t t = 1; t < nt; ++t)
    for (std::size_t i = row_begin(t); i < row_begin(t + 1); ++i) owner[i] = static_cast<std::uint32_t>(t);
  std::vector<std::uint8_t> mixed(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k)
      if (owner[nbr_j_[k]] != owner[i]) mixed[nbr_j_[k]] = 1;
  std::vector<std::uint32_t> slot(nbr_j_.size(), 0), rs(n + 1, 0);
  std::uint32_t nslots = 0;
  for (std::size_t k = 0; k < nbr_j_.size(); ++k)
    if (mixed[nbr_j_[k]]) {
      slot[k] = nslots++;
      ++rs[nbr_j_[k] + 1];
    }
  std::partial_sum(rs.begin(), rs.end(), rs.begin());
  std::vector<std::uint32_t> rev(nslots);
  {
    std::vector<std::uint32_t> fill(rs.begin(), rs.end() - 1);
    for (std::size_t k = 0; k < nbr_j_.size(); ++k)
      if (mixed[nbr_j_[k]]) rev[fill[nbr_j_[k]]++] = slot[k];
  }
  const bool any = nslots > 0;  // (a mixed particle has a slot; one thread: none)
  if (!any) slot.clear();
  row_owner_.swap(owner);
  mixed_.swap(mixed);
  slot_of_.swap(slot);
  rev_start_.swap(rs);
  rev_slot_.swap(rev);
  std::vector<double>(static_cast<std::size_t>(nslots) * kForceComponents).swap(pair_out_);
  std::vector<double>(any ? n * kForceComponents : 0).swap(row_out_);
}

template <RollingModel R, bool Twist, bool Bond, bool Record>
void System::pair_rows(std::size_t t, std::size_t& bad) {
  // Runs inside the step's parallel region. Three passes over batches of whole rows:
  //  1. for every listed pair: the periodic distance; touching pairs (and, with the bond, pairs
  //     whose bridge still exists) are compacted into the batch, the rest have their springs
  //     relaxed. No data-dependent branch per pair.
  //  2. over the compacted batch: a gather loop, then a loop without branches or gathers that
  //     the compiler vectorises (omp simd): everything that does not depend on the history
  //     (normal, overlap, Hertz coefficients, velocities at the contact point, normal force,
  //     rolling / twisting angular velocities, epsd3 stiffness and damping, the cdt torque).
  //  3. over the batch, in list order, the history-dependent part (tangential spring, rolling,
  //     twisting, bond) and the force scatter.
  // Each contact sees the same arithmetic in the same order as a one-pass loop would: the
  // results do not depend on the batch size (built without FMA contraction they are the
  // one-pass kernel's to the bit; docs/performance.md).
  const double lx = cfg_.width_x, ly = cfg_.width_y, dt = cfg_.timestep;
  // The history layout of ContactModel::from_spec as compile-time constants (checked against the
  // model in force_pass): fixed-length stores and offsets instead of a memset call per pair.
  using Layout = HistoryLayout<R, Twist, Bond>;
  constexpr std::size_t stride = Layout::kStride;
  const ContactModel& m = model_;
  const double* __restrict px = p_.x.data(); const double* __restrict py = p_.y.data();
  const double* __restrict pz = p_.z.data();
  const double* __restrict vx = p_.vx.data(); const double* __restrict vy = p_.vy.data();
  const double* __restrict vz = p_.vz.data();
  const double* __restrict wx = p_.wx.data(); const double* __restrict wy = p_.wy.data();
  const double* __restrict wz = p_.wz.data();
  const double* __restrict rad = p_.radius.data();
  const PairConstants* __restrict pc = pair_c_.data();
  const std::uint32_t* __restrict start = nbr_start_.data();
  const std::uint32_t* __restrict nj = nbr_j_.data();
  double* __restrict hist = hist_.data();
  const double max_ov = cfg_.max_overlap;
  std::vector<ContactRecord>* rec = nullptr;
  if constexpr (Record) {
    rec = &rec_pair_[t];
    rec->clear();
  }
  const std::size_t i_begin = row_begin(t), i_end = row_begin(t + 1);
  PairBatch& b = batch_[t];
  // Outputs (see thread_buf_): a contribution to a particle that only this thread's rows
  // reach is added to its buffer (zeroed by the previous wall pass); one to a mixed particle
  // goes to its pair's slot, a mixed row's own sum to row_out_.
  double* __restrict f = thread_buf_[t].data();
  const std::uint8_t* __restrict mixed = mixed_.data();
  const std::uint32_t* __restrict slot_of = slot_of_.data();
  double* __restrict po = pair_out_.data();
  double* __restrict ro = row_out_.data();
  std::size_t i = i_begin;
  while (i < i_end) {
    // ---- pass 1: distances of whole rows until the batch holds kBatch candidates ----------
    std::size_t cnt = 0, zc = 0;  // compacted candidates, pairs out of contact
    const std::size_t row0 = i;
    while (i < i_end && cnt < PairBatch::kBatch) {
      const std::size_t len = start[i + 1] - start[i];
      if (std::max(cnt, zc) + len > b.capacity) b.reserve(std::max(cnt, zc) + len + PairBatch::kBatch);
      const double xi = px[i], yi = py[i], zi = pz[i], ri = rad[i];
      std::uint32_t* __restrict bk = b.k.data();
      std::uint32_t* __restrict bi = b.row.data();
      std::uint32_t* __restrict zk = b.zero_k.data();
      std::uint32_t* __restrict bj = b.j.data();
      double* __restrict bx = b.dx.data(); double* __restrict by = b.dy.data();
      double* __restrict bz = b.dz.data(); double* __restrict bs = b.rsum.data();
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        const std::uint32_t j = nj[k];
        const double dx = wrap_delta(xi - px[j], lx), dy = wrap_delta(yi - py[j], ly), dz = zi - pz[j];
        const double rsum = ri + rad[j];
        const bool touching = dx * dx + dy * dy + dz * dz < rsum * rsum;
        bool keep = touching;
        if constexpr (Bond) {
          keep = touching || hist[k * stride + Layout::kOffBond] != 0.0;
          b.touch[cnt] = touching ? 1 : 0;
        }
        bk[cnt] = k; bi[cnt] = static_cast<std::uint32_t>(i); bj[cnt] = j;
        bx[cnt] = dx; by[cnt] = dy; bz[cnt] = dz; bs[cnt] = rsum;
        cnt += keep ? 1 : 0;
        zk[zc] = k;  // out of contact: its springs relax (below)
        zc += touching ? 0 : 1;
      }
      ++i;
    }
    // Out of contact: springs relax and the slot adds nothing; only a bridge may still pull
    // (Eq. 6, pass 3).
    for (std::size_t z = 0; z < zc; ++z) {
      const std::size_t k = b.zero_k[z];
      double* h = hist + k * stride;
      for (int s = 0; s < Layout::kWallStride; ++s) h[s] = 0.0;
      if (mixed[nj[k]] != 0) {
        double* o = po + static_cast<std::size_t>(slot_of[k]) * kForceComponents;
        for (int s = 0; s < kForceComponents; ++s) o[s] = 0.0;
      }
    }
    // ---- pass 2: everything that does not depend on the history (vectorised) ---------------
    // normal, overlap, Hertz coefficients, relative velocities at the contact point, the
    // normal force, the rolling / twisting angular velocities and (cdt) the rolling torque.
    {
      const std::uint32_t* __restrict bk = b.k.data();
      const std::uint32_t* __restrict bi = b.row.data();
      const std::uint32_t* __restrict bj = b.j.data();
      const double* __restrict bx = b.dx.data(); const double* __restrict by = b.dy.data();
      const double* __restrict bz = b.dz.data(); const double* __restrict bs = b.rsum.data();
      double* __restrict nx = b.nx.data(); double* __restrict ny = b.ny.data();
      double* __restrict nz = b.nz.data(); double* __restrict bd = b.delta.data();
      double* __restrict bkt = b.kt.data(); double* __restrict bgt = b.gt.data();
      double* __restrict bkn = b.kn.data(); double* __restrict bgn = b.gn.data();
      double* __restrict bre = b.r_eff.data(); double* __restrict bme = b.m_eff.data();
      double* __restrict bie = b.i_eff.data();
      double* __restrict dist = b.dist.data(); double* __restrict bvn = b.vn.data();
      double* __restrict bfn = b.fn.data();
      double* __restrict tvx = b.vtx.data(); double* __restrict tvy = b.vty.data();
      double* __restrict tvz = b.vtz.data();
      double* __restrict rwx = b.wrx.data(); double* __restrict rwy = b.wry.data();
      double* __restrict rwz = b.wrz.data(); double* __restrict bws = b.ws.data();
      double* __restrict bkr = b.kr.data(); double* __restrict bdr = b.damp_r.data();
      double* __restrict gri = b.ri.data(); double* __restrict grj = b.rj.data();
      double* __restrict gvx = b.vrx.data(); double* __restrict gvy = b.vry.data();
      double* __restrict gvz = b.vrz.data();
      double* __restrict gwix = b.wix.data(); double* __restrict gwiy = b.wiy.data();
      double* __restrict gwiz = b.wiz.data();
      double* __restrict gwjx = b.wjx.data(); double* __restrict gwjy = b.wjy.data();
      double* __restrict gwjz = b.wjz.data();
      // the model's constants as locals: loads through the model reference inside the loop
      // below stop GCC from vectorising it
      const ElasticPair el = m.elastic;
      const double xi_d = m.xi;
      const Epsd3Params ep = m.epsd3;
      // gathers into the batch (scalar loads; the loop below then reads contiguous arrays)
      for (std::size_t c = 0; c < cnt; ++c) {
        const PairConstants& pk = pc[bk[c]];
        bre[c] = pk.r_eff;
        bme[c] = pk.m_eff;
        bie[c] = pk.i_eff;
        const std::uint32_t ii = bi[c], j = bj[c];
        gri[c] = rad[ii]; grj[c] = rad[j];
        gvx[c] = vx[ii] - vx[j]; gvy[c] = vy[ii] - vy[j]; gvz[c] = vz[ii] - vz[j];
        gwix[c] = wx[ii]; gwiy[c] = wy[ii]; gwiz[c] = wz[ii];
        gwjx[c] = wx[j]; gwjy[c] = wy[j]; gwjz[c] = wz[j];
      }
      // Written in scalar components: a Vec3 temporary inside an omp-simd loop becomes a
      // per-lane array that GCC 12 cannot vectorise (a 3-element group). The operations and
      // their order are those of the Vec3 expressions in the comments, so the numbers are the
      // same as the one-pass kernel's.
#pragma omp simd
      for (std::size_t c = 0; c < cnt; ++c) {
        const double rsq = bx[c] * bx[c] + by[c] * by[c] + bz[c] * bz[c];
        const double r = std::sqrt(rsq);
        const double inv = 1.0 / r;
        const double n_x = bx[c] * inv, n_y = by[c] * inv, n_z = bz[c] * inv;  // nrm = d / r
        nx[c] = n_x; ny[c] = n_y; nz[c] = n_z;
        dist[c] = r;
        const double delta = bs[c] - r;
        bd[c] = delta;
        const double ri = gri[c], rj = grj[c];
        // a pair held only by its bridge (delta < 0) gets NaN coefficients that are not read
        const HertzCoefficients hc = hertz_coefficients(el, xi_d, bre[c], bme[c], delta);
        bkt[c] = hc.kt; bgt[c] = hc.gt;
        const double vr_x = gvx[c], vr_y = gvy[c], vr_z = gvz[c];
        const double vn = vr_x * n_x + vr_y * n_y + vr_z * n_z;  // dot(vr, nrm)
        bvn[c] = vn;
        const double cri = ri - 0.5 * delta, crj = rj - 0.5 * delta;
        // vt = vr - nrm vn - cross(wi cri + wj crj, nrm)
        const double u_x = gwix[c] * cri + gwjx[c] * crj, u_y = gwiy[c] * cri + gwjy[c] * crj,
                     u_z = gwiz[c] * cri + gwjz[c] * crj;
        tvx[c] = (vr_x - n_x * vn) - (u_y * n_z - u_z * n_y);
        tvy[c] = (vr_y - n_y * vn) - (u_z * n_x - u_x * n_z);
        tvz[c] = (vr_z - n_z * vn) - (u_x * n_y - u_y * n_x);
        const double fn = hertz_normal_force(hc, delta, vn);
        bfn[c] = fn;
        if constexpr (R != RollingModel::kNone || Twist) {
          // wrel = wi - wj, ws = dot(wrel, nrm), wr = wrel - nrm ws
          const double q_x = gwix[c] - gwjx[c], q_y = gwiy[c] - gwjy[c], q_z = gwiz[c] - gwjz[c];
          const double ws = q_x * n_x + q_y * n_y + q_z * n_z;
          bws[c] = ws;
          double wr_x = q_x - n_x * ws, wr_y = q_y - n_y * ws, wr_z = q_z - n_z * ws;
          if constexpr (R == RollingModel::kCdt) {  // cdt_rolling_torque(wr, mu_r, r*, fn)
            const double w2 = wr_x * wr_x + wr_y * wr_y + wr_z * wr_z;
            const double k = -ep.mu_r * bre[c] * std::abs(fn) / std::sqrt(w2);
            const bool rolling = w2 > 0.0;
            wr_x = rolling ? wr_x * k : 0.0;
            wr_y = rolling ? wr_y * k : 0.0;
            wr_z = rolling ? wr_z * k : 0.0;
          }
          if constexpr (R == RollingModel::kEpsd3) {
            const double kr = epsd3_stiffness(ep, bre[c], hc.kn);
            bkr[c] = kr;
            bdr[c] = epsd3_damping(ep, bie[c], kr);
          }
          if constexpr (R == RollingModel::kJiang) { bkn[c] = hc.kn; bgn[c] = hc.gn; }
          rwx[c] = wr_x; rwy[c] = wr_y; rwz[c] = wr_z;  // cdt: the rolling torque itself
        }
      }
    }
    // ---- pass 3: history, torques, scatter, in list order ----------------------------------
    std::size_t row = row0;
    Vec3 fi, ti;
    auto flush = [&](std::size_t r) {
      double* fo = (mixed[r] != 0 ? ro : f) + kForceComponents * r;
      if (mixed[r] != 0) {
        fo[0] = fi.x; fo[1] = fi.y; fo[2] = fi.z;
        fo[3] = ti.x; fo[4] = ti.y; fo[5] = ti.z;
      } else {
        fo[0] += fi.x; fo[1] += fi.y; fo[2] += fi.z;
        fo[3] += ti.x; fo[4] += ti.y; fo[5] += ti.z;
      }
      fi = Vec3{}; ti = Vec3{};
    };
    for (std::size_t c = 0; c < cnt; ++c) {
      const std::size_t ii = b.row[c];
      while (row < ii) flush(row++);
      const std::uint32_t k = b.k[c];
      const std::uint32_t j = b.j[c];
      double* h = hist + k * stride;
      const Vec3 nrm{b.nx[c], b.ny[c], b.nz[c]};
      const double delta = b.delta[c];
      const double vn = b.vn[c];
      if constexpr (Bond) {
        if (b.touch[c] == 0) {  // separated, the bridge still exists (Eq. 6)
          const double rsum = b.rsum[c], r = b.dist[c];
          const double fb = bond_force(m.bond, rsum, r - rsum, vn, h[Layout::kOffBond]);
          if (fb > 0.0) {
            const Vec3 fc = nrm * (-fb);
            if constexpr (Record)
              rec->push_back({static_cast<std::uint32_t>(ii), j, fc,
                              Vec3{px[ii], py[ii], pz[ii]} - nrm * (0.5 * (r + rad[ii] - rad[j]))});
            fi += fc;
            if (mixed[j] != 0) {  // its torque entries stay zero
              double* o = po + static_cast<std::size_t>(slot_of[k]) * kForceComponents;
              o[0] = fc.x; o[1] = fc.y; o[2] = fc.z;
            } else {
              double* fj = f + kForceComponents * j;
              fj[0] -= fc.x; fj[1] -= fc.y; fj[2] -= fc.z;
            }
          }
          continue;
        }
      }
      if (delta > max_ov * std::min(b.ri[c], b.rj[c])) bad = std::min(bad, ii);
      const double r_eff = b.r_eff[c];
      const double fn = b.fn[c];
      const double cri = b.ri[c] - 0.5 * delta, crj = b.rj[c] - 0.5 * delta;
      const Vec3 vt{b.vtx[c], b.vty[c], b.vtz[c]};
      Vec3 s{h[0], h[1], h[2]};
      bool sliding = false;
      const Vec3 ft = tangential_force(s, vt, nrm, b.kt[c], b.gt[c], m.mu_pp, fn, dt, sliding);
      h[0] = s.x; h[1] = s.y; h[2] = s.z;
      Vec3 force = nrm * fn + ft;
      const Vec3 nxft = cross(nrm, ft);
      Vec3 tq_i = nxft * (-cri);
      Vec3 tq_j = nxft * (-crj);
      if constexpr (R != RollingModel::kNone) {
        const Vec3 wr{b.wrx[c], b.wry[c], b.wrz[c]};
        Vec3 mr;
        if constexpr (R == RollingModel::kCdt) {
          mr = wr;  // computed in pass 2 (no history)
        } else {
          double* hr = h + Layout::kOffRolling;
          Vec3 th{hr[0], hr[1], hr[2]};
          bool lim = false;
          if constexpr (R == RollingModel::kJiang)
            mr = jiang_rolling_torque(th, wr, nrm, m.chi, r_eff, b.kn[c], b.gn[c], fn, dt, lim);
          else
            mr = epsd3_rolling_torque_kr(th, wr, nrm, m.epsd3, r_eff, b.kr[c], b.damp_r[c], fn, dt, lim);
          hr[0] = th.x; hr[1] = th.y; hr[2] = th.z;
        }
        tq_i += mr;
        tq_j -= mr;
      }
      if constexpr (Twist) {
        bool lim = false;
        const double ms = jiang_twisting_torque(h[Layout::kOffTwisting], b.ws[c], m.chi, r_eff, b.kt[c],
                                                b.gt[c], m.mu_pp, fn, dt, lim);
        tq_i += nrm * ms;
        tq_j -= nrm * ms;
      }
      if constexpr (Bond) {
        const double fb = bond_force(m.bond, b.rsum[c], -delta, vn, h[Layout::kOffBond]);
        force -= nrm * fb;
      }
      if constexpr (Record)
        rec->push_back({static_cast<std::uint32_t>(ii), j, force, Vec3{px[ii], py[ii], pz[ii]} - nrm * cri});
      fi += force;
      ti += tq_i;
      if (mixed[j] != 0) {
        double* o = po + static_cast<std::size_t>(slot_of[k]) * kForceComponents;
        o[0] = force.x; o[1] = force.y; o[2] = force.z;
        o[3] = tq_j.x; o[4] = tq_j.y; o[5] = tq_j.z;
      } else {
        double* fj = f + kForceComponents * j;
        fj[0] -= force.x; fj[1] -= force.y; fj[2] -= force.z;
        fj[3] += tq_j.x; fj[4] += tq_j.y; fj[5] += tq_j.z;
      }
    }
    while (row < i) flush(row++);
  }
#pragma omp barrier
}

template <RollingModel R, bool Twist, bool Kick, bool Record>
void System::wall_rows(std::size_t t, std::size_t& bad, std::size_t& bad_speed) {
  // Runs inside the step's parallel region: sums the pair pass's outputs per particle (in the
  // order of pair_out_'s comment), adds gravity, floor and cone, and with Kick the second half
  // kick.
  const std::size_t n = p_.size();
  const double dt = cfg_.timestep, g = cfg_.gravity;
  const ContactModel& m = model_;
  using Layout = HistoryLayout<R, Twist, false>;  // wall records carry no bond
  constexpr auto ws = static_cast<std::size_t>(Layout::kWallStride);
  const bool have_cone = cone_.has_value();
  const ConeState cone = have_cone ? *cone_ : ConeState{};
  const double cone_top = cone.tip.z + cone.geometry.top();
  const double half = 0.5 * dt;
  const bool disk = cfg_.floor_radius > 0.0;
  const double disk_r2 = cfg_.floor_radius * cfg_.floor_radius;
  constexpr double kMaxSpeed2 = kMaxSpeed * kMaxSpeed;
  const double max_ov = cfg_.max_overlap;
  std::vector<ContactRecord>* rec = nullptr;
  if constexpr (Record) {
    rec = &rec_wall_[t];
    rec->clear();
  }

  // One wall contact (floor or cone) of particle i: normal `nrm` from the wall to the centre,
  // overlap `delta`, lever from the centre to the contact point, wall velocity `vw`.
  auto wall_contact = [&](std::size_t i, double* h, const Vec3& nrm, double delta, double lever,
                          const Vec3& vw, double mu, Vec3& force, Vec3& torque) {
    const double ri = p_.radius[i], mi = p_.mass[i];
    const HertzCoefficients c = hertz_coefficients(m.elastic, m.xi, ri, mi, delta);
    const Vec3 vi{p_.vx[i], p_.vy[i], p_.vz[i]};
    const Vec3 wi{p_.wx[i], p_.wy[i], p_.wz[i]};
    const Vec3 vr = vi - vw;
    const double vn = dot(vr, nrm);
    const Vec3 vt = vr - nrm * vn - cross(wi * lever, nrm);
    const double fn = hertz_normal_force(c, delta, vn);
    Vec3 s{h[0], h[1], h[2]};
    bool sliding = false;
    const Vec3 ft = tangential_force(s, vt, nrm, c.kt, c.gt, mu, fn, dt, sliding);
    h[0] = s.x; h[1] = s.y; h[2] = s.z;
    force = nrm * fn + ft;
    torque = cross(nrm, ft) * (-lever);
    const double wsn = dot(wi, nrm);
    if constexpr (R != RollingModel::kNone) {
      const Vec3 wr = wi - nrm * wsn;
      // epsd3 inertia of the grain against a wall, as LIGGGHTS: (I/(m r^2) + 1) m r^2.
      const double ii = (R == RollingModel::kEpsd3) ? (kInertiaFactor + 1.0) * mi * ri * ri : 0.0;
      torque += rolling_torque<R>(h + Layout::kOffRolling, wr, nrm, m, ri, c.kn, c.gn, ii, fn, dt);
    }
    if constexpr (Twist) {
      bool lim = false;
      torque += nrm * jiang_twisting_torque(h[Layout::kOffTwisting], wsn, m.chi, ri, c.kt, c.gt, mu, fn,
                                            dt, lim);
    }
  };

  {
    std::vector<ConeHit>& hits = slots_[t].cone_hits;
    hits.clear();
    const double* __restrict po = pair_out_.data();
    const double* __restrict ro = row_out_.data();
    const std::uint8_t* __restrict mixed = mixed_.data();
    const std::uint32_t* __restrict owner = row_owner_.data();
    const std::uint32_t* __restrict rs = rev_start_.data();
    const std::uint32_t* __restrict rv = rev_slot_.data();
    double* const* bufs = buf_ptr_.data();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      // The pair forces on i in the order of a one-thread pass: the rows before i in row order,
      // then i's own row (the 0.0 + gives a zero the sign that pass's buffer sum gave it).
      // Reached by one thread's rows only: that thread's buffer holds exactly that sum. Mixed:
      // its slots in row order, then its own row.
      double acc[kForceComponents];
      if (mixed[i] == 0) {
        double* bi = bufs[owner[i]] + kForceComponents * i;
        for (int k = 0; k < kForceComponents; ++k) {
          acc[k] = 0.0 + bi[k];
          bi[k] = 0.0;
        }
      } else {
        double sum[kForceComponents] = {0, 0, 0, 0, 0, 0};
        for (std::uint32_t q = rs[i]; q < rs[i + 1]; ++q) {
          const double* o = po + static_cast<std::size_t>(rv[q]) * kForceComponents;
          sum[0] -= o[0]; sum[1] -= o[1]; sum[2] -= o[2];
          sum[3] += o[3]; sum[4] += o[4]; sum[5] += o[5];
        }
        const double* own = ro + kForceComponents * i;
        for (int k = 0; k < kForceComponents; ++k) acc[k] = 0.0 + (sum[k] + own[k]);
      }
      Vec3 f{acc[0], acc[1], acc[2] - p_.mass[i] * g};
      Vec3 tq{acc[3], acc[4], acc[5]};
      const double ri = p_.radius[i];
      // floor z = 0
      double* hf = &floor_hist_[i * ws];
      const double zf = p_.z[i];
      // Plane z = 0, or the solid disk rho <= R, z <= 0: exact sphere distance to its top
      // face (rho <= R), its rim edge (rho > R, z > 0) or its side (z <= 0).
      Vec3 nf{0.0, 0.0, 1.0};
      double df = zf;
      if (disk && zf < ri) {
        const double ex = p_.x[i] - cfg_.floor_cx, ey = p_.y[i] - cfg_.floor_cy;
        const double rho2 = ex * ex + ey * ey;
        if (rho2 > disk_r2) {
          const double rho = std::sqrt(rho2), out = rho - cfg_.floor_radius;
          const double ez = zf > 0.0 ? zf : 0.0;
          df = std::sqrt(out * out + ez * ez);
          nf = Vec3{ex / rho * out / df, ey / rho * out / df, ez / df};
        }
      }
      if (df < ri) {
        const double delta = ri - df;
        if (delta > max_ov * ri) bad = std::min(bad, i);
        Vec3 fw, tw;
        wall_contact(i, hf, nf, delta, df, Vec3{}, m.mu_floor, fw, tw);
        if constexpr (Record)
          rec->push_back({static_cast<std::uint32_t>(i), ContactRecord::kFloor, fw,
                          Vec3{p_.x[i], p_.y[i], p_.z[i]} - nf * df});
        f += fw;
        tq += tw;
      } else if (hf[0] != 0.0 || hf[1] != 0.0 || hf[2] != 0.0) {
        for (std::size_t s = 0; s < ws; ++s) hf[s] = 0.0;
      }
      // cone
      double* hc = &cone_hist_[i * ws];
      bool touching = false;
      if (have_cone && p_.z[i] - ri < cone_top) {
        const Vec3 xi{p_.x[i], p_.y[i], p_.z[i]};
        // nearest periodic image of the cone axis
        const Vec3 tip{xi.x - wrap_delta(xi.x - cone.tip.x, cfg_.width_x),
                       xi.y - wrap_delta(xi.y - cone.tip.y, cfg_.width_y), cone.tip.z};
        const double dx = xi.x - tip.x, dy = xi.y - tip.y;
        const double rr = cone.geometry.radius + ri;
        if (dx * dx + dy * dy < rr * rr && p_.z[i] + ri > tip.z) {
          const ConeDistance cd = cone_distance(cone.geometry, tip, xi);
          if (cd.distance < ri) {
            touching = true;
            const double delta = ri - cd.distance;
            if (delta > max_ov * ri) bad = std::min(bad, i);
            Vec3 fw, tw;
            wall_contact(i, hc, cd.normal, delta, cd.distance, cone.velocity, m.mu_cone, fw, tw);
            if constexpr (Record)
              rec->push_back({static_cast<std::uint32_t>(i), ContactRecord::kCone, fw,
                              xi - cd.normal * cd.distance});
            f += fw;
            tq += tw;
            // reaction torque about the tip (approx. for rolling)
            hits.push_back({fw, cross(cd.point - tip, fw) + tw});
          }
        }
      }
      if (!touching && (hc[0] != 0.0 || hc[1] != 0.0 || hc[2] != 0.0))
        for (std::size_t s = 0; s < ws; ++s) hc[s] = 0.0;
      p_.fx[i] = f.x; p_.fy[i] = f.y; p_.fz[i] = f.z;
      p_.tx[i] = tq.x; p_.ty[i] = tq.y; p_.tz[i] = tq.z;
      if (!std::isfinite(f.x + f.y + f.z + tq.x + tq.y + tq.z)) bad = std::min(bad, i);
      if constexpr (Kick) {
        const double a = half * inv_mass_[i], b = half * inv_inertia_[i];
        const double ux = p_.vx[i] + a * f.x, uy = p_.vy[i] + a * f.y, uz = p_.vz[i] + a * f.z;
        p_.vx[i] = ux; p_.vy[i] = uy; p_.vz[i] = uz;
        p_.wx[i] += b * tq.x; p_.wy[i] += b * tq.y; p_.wz[i] += b * tq.z;
        if (!(ux * ux + uy * uy + uz * uz < kMaxSpeed2)) bad_speed = std::min(bad_speed, i);
      }
    }
  }
}

template <RollingModel R, bool Twist, bool Bond, bool Kick, bool Record>
void System::force_pass() {
  // One parallel region: pair forces into per-thread buffers, barrier, then per particle the
  // buffer sum, gravity, walls, cone and (Kick) the second half kick of velocity Verlet.
  const std::size_t n = p_.size();
  using Layout = HistoryLayout<R, Twist, Bond>;
  if (model_.stride != Layout::kStride || model_.wall_stride != Layout::kWallStride ||
      (history_size(R) > 0 && model_.off_rolling != Layout::kOffRolling) ||
      (Twist && model_.off_twisting != Layout::kOffTwisting) || (Bond && model_.off_bond != Layout::kOffBond))
    throw ComputeError("contact history layout of the model (stride " + std::to_string(model_.stride) +
                       ") differs from the kernel's (" + std::to_string(Layout::kStride) + ")");
  const auto nt = static_cast<std::size_t>(cfg_.threads);
  if (thread_buf_.size() != nt) thread_buf_.resize(nt);
  buf_ptr_.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    if (thread_buf_[t].size() != n * kForceComponents) thread_buf_[t].assign(n * kForceComponents, 0.0);
    buf_ptr_[t] = thread_buf_[t].data();
  }
  if (mixed_.size() != n || rev_start_.size() != n + 1) index_pairs();  // (rebuilds and deserialize do it)
  if (slots_.size() != nt) slots_.resize(nt);
  if (batch_.size() != nt) batch_.resize(nt);
  for (auto& b : batch_)
    if (b.capacity < 2 * PairBatch::kBatch) b.reserve(2 * PairBatch::kBatch);
  if constexpr (Record) {
    rec_pair_.resize(nt);
    rec_wall_.resize(nt);
  }
#pragma omp parallel num_threads(cfg_.threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
    std::size_t bad_pair = kNone, bad_wall = kNone, bad_speed = kNone;
    pair_rows<R, Twist, Bond, Record>(t, bad_pair);  // ends with a barrier
    wall_rows<R, Twist, Kick, Record>(t, bad_wall, bad_speed);
    slots_[t].bad_pair = bad_pair;
    slots_[t].bad_wall = bad_wall;
    slots_[t].bad_speed = bad_speed;
  }
  std::size_t bad_pair = std::numeric_limits<std::size_t>::max(), bad_wall = bad_pair,
              bad_speed = bad_pair;
  Vec3 cf, ct;  // in particle order, whatever the split (see ThreadSlot)
  for (const auto& s : slots_) {
    bad_pair = std::min(bad_pair, s.bad_pair);
    bad_wall = std::min(bad_wall, s.bad_wall);
    bad_speed = std::min(bad_speed, s.bad_speed);
    for (const ConeHit& h : s.cone_hits) {
      cf -= h.force;
      ct -= h.torque;
    }
  }
  if (cone_) {
    cone_->force = Vec3{} + cf;
    cone_->torque = Vec3{} + ct;
  }
  if constexpr (Record) {
    contacts_.clear();
    for (const auto* part : {&rec_pair_, &rec_wall_})
      for (const auto& r : *part) contacts_.insert(contacts_.end(), r.begin(), r.end());
  }
  if (bad_pair != std::numeric_limits<std::size_t>::max())
    diverged(bad_pair, "overlap beyond " + format_number(cfg_.max_overlap) + " of the smaller radius");
  if (bad_wall != std::numeric_limits<std::size_t>::max())
    diverged(bad_wall, "non-finite force or wall overlap beyond " + format_number(cfg_.max_overlap) +
                           " of its radius");
  if (bad_speed != std::numeric_limits<std::size_t>::max())
    diverged(bad_speed, "speed above " + format_number(kMaxSpeed) + " m/s (energy blow-up)");
}

template <bool Kick>
void System::dispatch_forces() {
  const bool tw = model_.twisting == TwistingModel::kJiang;
  const bool bond = model_.cohesive;
  auto run = [this](auto rolling_tag, auto twist_tag, auto bond_tag) {
    constexpr RollingModel R = decltype(rolling_tag)::value;
    constexpr bool T = decltype(twist_tag)::value;
    constexpr bool B = decltype(bond_tag)::value;
    if (record_) force_pass<R, T, B, Kick, true>();
    else force_pass<R, T, B, Kick, false>();
  };
  using RN = std::integral_constant<RollingModel, RollingModel::kNone>;
  using RJ = std::integral_constant<RollingModel, RollingModel::kJiang>;
  using RE = std::integral_constant<RollingModel, RollingModel::kEpsd3>;
  using RC = std::integral_constant<RollingModel, RollingModel::kCdt>;
  using T1 = std::true_type;
  using F0 = std::false_type;
  auto with_rolling = [&](auto r) {
    if (tw) { if (bond) run(r, T1{}, T1{}); else run(r, T1{}, F0{}); }
    else { if (bond) run(r, F0{}, T1{}); else run(r, F0{}, F0{}); }
  };
  switch (model_.rolling) {
    case RollingModel::kNone: with_rolling(RN{}); break;
    case RollingModel::kJiang: with_rolling(RJ{}); break;
    case RollingModel::kEpsd3: with_rolling(RE{}); break;
    case RollingModel::kCdt: with_rolling(RC{}); break;
  }
}

void System::compute_forces() {
  if (needs_rebuild()) rebuild();
  dispatch_forces<false>();
}

void System::step() {
  const std::size_t n = p_.size();
  const double dt = cfg_.timestep, half = 0.5 * dt;
  const double lx = cfg_.width_x, ly = cfg_.width_y;
  const double lim2 = 0.25 * cfg_.skin * cfg_.skin;
  // First half kick and drift, fused with the neighbour-list displacement check (one region).
  bool moved = false;
#pragma omp parallel for num_threads(cfg_.threads) schedule(static) reduction(|| : moved)
  for (std::size_t i = 0; i < n; ++i) {
    const double a = half * inv_mass_[i], b = half * inv_inertia_[i];
    p_.vx[i] += a * p_.fx[i]; p_.vy[i] += a * p_.fy[i]; p_.vz[i] += a * p_.fz[i];
    p_.wx[i] += b * p_.tx[i]; p_.wy[i] += b * p_.ty[i]; p_.wz[i] += b * p_.tz[i];
    double x = p_.x[i] + dt * p_.vx[i];
    double y = p_.y[i] + dt * p_.vy[i];
    if (x < 0.0) x += lx; else if (x >= lx) x -= lx;
    if (y < 0.0) y += ly; else if (y >= ly) y -= ly;
    const double z = p_.z[i] + dt * p_.vz[i];
    p_.x[i] = x; p_.y[i] = y; p_.z[i] = z;
    const double dx = wrap_delta(x - x0_[i], lx), dy = wrap_delta(y - y0_[i], ly), dz = z - z0_[i];
    moved = moved || (dx * dx + dy * dy + dz * dz > lim2);
  }
  if (cone_) cone_->tip += cone_->velocity * dt;
  time_ += dt;
  ++steps_;
  if (moved || force_rebuild_) rebuild();
  dispatch_forces<true>();  // forces, walls, cone and the second half kick (one region)
}

void System::diverged(std::size_t i, const std::string& what) const {
  // A grain deep inside the cone was not brought there by a too large time step: the cone was
  // placed into it (or pushed through it): say so instead of blaming dt.
  std::string cause;
  if (cone_) {
    const Vec3 c{cone_->tip.x + wrap_delta(p_.x[i] - cone_->tip.x, cfg_.width_x),
                 cone_->tip.y + wrap_delta(p_.y[i] - cone_->tip.y, cfg_.width_y), p_.z[i]};
    const double overlap = p_.radius[i] - cone_distance(cone_->geometry, cone_->tip, c).distance;
    if (overlap > cfg_.max_overlap * p_.radius[i])
      cause = "; cause: the grain overlaps the cone by " + format_number(overlap * 1e3) +
              " mm (a cone placed into the layer: start it higher with cone.gap)";
  }
  if (cause.empty())
    cause = "; likely cause: time step dt = " + format_number(cfg_.timestep) +
            " s too large for the contact stiffness (see run.rayleigh_fraction), or overlapping "
            "start positions";
  throw ComputeError(
      "run diverged at step " + std::to_string(steps_) + " (t = " + format_number(time_) +
      " s): particle id " + std::to_string(p_.id[i]) + " at (" + format_number(p_.x[i] * 1e3) +
      ", " + format_number(p_.y[i] * 1e3) + ", " + format_number(p_.z[i] * 1e3) + ") mm: " + what +
      cause + "; the last good checkpoint is kept");
}

std::size_t System::contact_count() const {
  std::size_t c = 0;
  const auto stride = static_cast<std::size_t>(model_.stride);
  for (std::size_t k = 0; k < nbr_j_.size(); ++k)
    if (hist_[k * stride] != 0.0 || hist_[k * stride + 1] != 0.0 || hist_[k * stride + 2] != 0.0) ++c;
  return c;
}

std::size_t System::memory_bytes() const {
  std::size_t b = 0;
  for (const auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                        &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &inv_mass_,
                        &inv_inertia_, &x0_, &y0_, &z0_, &hist_, &floor_hist_, &cone_hist_})
    b += v->capacity() * sizeof(double);
  b += p_.id.capacity() * sizeof(std::int64_t);
  b += (nbr_start_.capacity() + nbr_j_.capacity()) * sizeof(std::uint32_t);
  b += pair_c_.capacity() * sizeof(PairConstants);
  for (const auto& t : thread_buf_) b += t.capacity() * sizeof(double);
  b += (pair_out_.capacity() + row_out_.capacity()) * sizeof(double) + mixed_.capacity();
  b += (row_owner_.capacity() + slot_of_.capacity() + rev_start_.capacity() + rev_slot_.capacity()) *
       sizeof(std::uint32_t);
  for (const auto& t : batch_) b += t.bytes();
  return b;
}

double System::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double v2 = p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
    const double w2 = p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i];
    if (inv_inertia_[i] == 0.0) continue;  // fixed grain
    e += 0.5 * p_.mass[i] * v2 + 0.5 * w2 / inv_inertia_[i];
  }
  return e;
}

double System::rms_speed() const {
  if (p_.size() == 0) return 0.0;
  double s = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    s += p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i];
  return std::sqrt(s / static_cast<double>(p_.size()));
}

double System::potential_energy() const {
  // Gravity plus the Hertz elastic energy 8/15 E* sqrt(r*) delta^(5/2) of every contact.
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += p_.mass[i] * cfg_.gravity * p_.z[i];
    if (p_.z[i] < p_.radius[i])
      e += 8.0 / 15.0 * model_.elastic.e_eff * std::sqrt(p_.radius[i]) *
           std::pow(p_.radius[i] - p_.z[i], 2.5);
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k) {
      const std::uint32_t j = nbr_j_[k];
      const double dx = wrap_delta(p_.x[i] - p_.x[j], cfg_.width_x);
      const double dy = wrap_delta(p_.y[i] - p_.y[j], cfg_.width_y);
      const double dz = p_.z[i] - p_.z[j];
      const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta <= 0.0) continue;
      const double r_eff = p_.radius[i] * p_.radius[j] / (p_.radius[i] + p_.radius[j]);
      e += 8.0 / 15.0 * model_.elastic.e_eff * std::sqrt(r_eff) * std::pow(delta, 2.5);
    }
  }
  return e;
}

void System::serialize(std::string& out) const {
  put(out, time_);
  put(out, steps_);
  put(out, rebuilds_);
  put(out, static_cast<std::uint8_t>(force_rebuild_));
  for (const auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                        &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &inv_mass_,
                        &inv_inertia_, &x0_, &y0_, &z0_, &hist_, &floor_hist_, &cone_hist_})
    put_vec(out, *v);
  put_vec(out, p_.id);
  put_vec(out, nbr_start_);
  put_vec(out, nbr_j_);
  put(out, static_cast<std::uint8_t>(cone_.has_value()));
  if (cone_) put(out, *cone_);
}

void System::deserialize(const std::string& in, std::size_t& pos) {
  time_ = get<double>(in, pos);
  steps_ = get<std::int64_t>(in, pos);
  rebuilds_ = get<std::int64_t>(in, pos);
  force_rebuild_ = get<std::uint8_t>(in, pos) != 0;
  for (auto* v : {&p_.x, &p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx,
                  &p_.fy, &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &inv_mass_,
                  &inv_inertia_, &x0_, &y0_, &z0_, &hist_, &floor_hist_, &cone_hist_})
    get_vec(in, pos, *v);
  get_vec(in, pos, p_.id);
  get_vec(in, pos, nbr_start_);
  get_vec(in, pos, nbr_j_);
  if (get<std::uint8_t>(in, pos) != 0) cone_ = get<ConeState>(in, pos);
  else cone_.reset();
  // Every per-particle array has one entry per particle and the neighbour list is a valid CSR
  // over them: a checkpoint that says otherwise is refused before a step indexes out of range.
  const std::size_t n = p_.size();
  for (const auto* v : {&p_.y, &p_.z, &p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz, &p_.fx, &p_.fy,
                        &p_.fz, &p_.tx, &p_.ty, &p_.tz, &p_.radius, &p_.mass, &inv_mass_,
                        &inv_inertia_, &x0_, &y0_, &z0_})
    if (v->size() != n) throw FileError("checkpoint is corrupted (particle arrays of different lengths)");
  if (p_.id.size() != n || nbr_start_.size() != n + 1 || nbr_start_.front() != 0 ||
      nbr_start_.back() != nbr_j_.size() || !std::is_sorted(nbr_start_.begin(), nbr_start_.end()))
    throw FileError("checkpoint is corrupted (neighbour list)");
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = nbr_start_[i]; k < nbr_start_[i + 1]; ++k)
      if (nbr_j_[k] <= i || nbr_j_[k] >= n || (k > nbr_start_[i] && nbr_j_[k] <= nbr_j_[k - 1]))
        throw FileError("checkpoint is corrupted (neighbour list)");
    if (!(p_.radius[i] > 0.0 && p_.mass[i] > 0.0 && inv_mass_[i] >= 0.0 && inv_inertia_[i] >= 0.0) ||
        !std::isfinite(p_.x[i] + p_.y[i] + p_.z[i] + p_.radius[i] + p_.mass[i]))
      throw FileError("checkpoint is corrupted (particle " + std::to_string(i) + ")");
  }
  if (hist_.size() != nbr_j_.size() * static_cast<std::size_t>(model_.stride) ||
      floor_hist_.size() != p_.size() * static_cast<std::size_t>(model_.wall_stride) ||
      cone_hist_.size() != floor_hist_.size())
    throw FileError("checkpoint was written with another contact model (history layout differs)");
  fill_pair_constants();  // derived data, after the checks above (it indexes the list)
}

}  // namespace granpen::dem
