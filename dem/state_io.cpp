// The system's state as bytes, for checkpoints: time, counters, particles, the neighbour
// list with its contact history, and the wall histories; the reader checks every size.
#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include <omp.h>

#include "core/error.hpp"
#include "dem/kernel_common.hpp"
#include "dem/tangential.hpp"

namespace granpen::dem {

namespace {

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

}  // namespace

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
