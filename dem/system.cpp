// The particle system: particles, construction, grains added or removed, diagnostics
// (contacts, memory, energies). The neighbour list, the kernels, the integrator and the state
// I/O are in their own files (dem/neighbour_list.cpp, pair_kernel.cpp, wall_kernel.cpp,
// integrator.cpp, state_io.cpp).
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

}  // namespace granpen::dem
