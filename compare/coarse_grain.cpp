#include "compare/coarse_grain.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"

namespace granpen::compare {
namespace detail {

// Abramowitz & Stegun (1964), 9.8.1-9.8.4, t = x / 3.75 [abramowitz1964]; coefficients as
// recalled, checked against std::cyl_bessel_i by the tests.
constexpr double kBesselSplit = 3.75;

double scaled_i0(double x) {
  if (x < kBesselSplit) {
    const double t2 = (x / kBesselSplit) * (x / kBesselSplit);
    const double i0 = 1.0 + t2 * (3.5156229 + t2 * (3.0899424 + t2 * (1.2067492 +
                      t2 * (0.2659732 + t2 * (0.0360768 + t2 * 0.0045813)))));
    return std::exp(-x) * i0;
  }
  const double u = kBesselSplit / x;
  const double p = 0.39894228 + u * (0.01328592 + u * (0.00225319 + u * (-0.00157565 +
                   u * (0.00916281 + u * (-0.02057706 + u * (0.02635537 + u * (-0.01647633 +
                   u * 0.00392377)))))));
  return p / std::sqrt(x);
}

double scaled_i1_over_x(double x) {
  if (x < kBesselSplit) {
    const double t2 = (x / kBesselSplit) * (x / kBesselSplit);
    const double i1x = 0.5 + t2 * (0.87890594 + t2 * (0.51498869 + t2 * (0.15084934 +
                       t2 * (0.02658733 + t2 * (0.00301532 + t2 * 0.00032411)))));
    return std::exp(-x) * i1x;
  }
  return scaled_i1(x) / x;
}

double scaled_i1(double x) {
  if (x < kBesselSplit) return x * scaled_i1_over_x(x);
  const double u = kBesselSplit / x;
  const double p = 0.39894228 + u * (-0.03988024 + u * (-0.00362018 + u * (0.00163801 +
                   u * (-0.01031555 + u * (0.02282967 + u * (-0.02895312 + u * (0.01787654 +
                   u * -0.00420059)))))));
  return p / std::sqrt(x);
}

}  // namespace detail

namespace {

constexpr double kMinCutoff = 2.0, kMaxCutoff = 10.0;
constexpr int kMaxSegmentPoints = 3;

// Gauss-Legendre nodes and weights on [0, 1] for 1, 2 and 3 points.
struct Quadrature {
  std::array<double, 3> s{}, w{};
  int n = 0;
};
Quadrature gauss_legendre(int n) {
  Quadrature q;
  q.n = n;
  if (n == 1) {
    q.s = {0.5, 0.0, 0.0};
    q.w = {1.0, 0.0, 0.0};
  } else if (n == 2) {
    const double d = 0.5 / std::sqrt(3.0);
    q.s = {0.5 - d, 0.5 + d, 0.0};
    q.w = {0.5, 0.5, 0.0};
  } else {
    const double d = 0.5 * std::sqrt(0.6);
    q.s = {0.5 - d, 0.5, 0.5 + d};
    q.w = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  }
  return q;
}

// A ring source: position in the half plane and the quantities it spreads, in the local
// (r, theta, z-down) frame at its own azimuth.
struct Source {
  double r = 0.0, z = 0.0;
  double mass = 0.0, volume = 0.0;
  double v_r = 0.0, v_t = 0.0, v_z = 0.0;              // velocity (mass sources)
  double t_rr = 0.0, t_tt = 0.0, t_zz = 0.0, t_rz = 0.0;  // stress moment [N m]
  bool kinetic = false;  // t_* is m v (x) v (kept apart: the kinetic stress needs -rho V V)
};

struct Frame {
  double r = 0.0, z = 0.0;
  double er_x = 1.0, er_y = 0.0;  // e_r; e_theta = (-er_y, er_x)
};

class Mapper {
 public:
  Mapper(const dem::Snapshot& s, const CoarseGrainSpec& spec)
      : lx_(s.width_x), ly_(s.width_y), ax_(spec.axis_x), ay_(spec.axis_y), zs_(spec.surface_z) {}
  Frame frame(double x, double y, double z) const {
    double dx = x - ax_, dy = y - ay_;
    dx -= lx_ * std::round(dx / lx_);
    dy -= ly_ * std::round(dy / ly_);
    Frame f;
    f.r = std::hypot(dx, dy);
    f.z = zs_ - z;
    if (f.r > 0.0) {
      f.er_x = dx / f.r;
      f.er_y = dy / f.r;
    }
    return f;
  }
  double min_image_x(double d) const { return d - lx_ * std::round(d / lx_); }
  double min_image_y(double d) const { return d - ly_ * std::round(d / ly_); }

 private:
  double lx_, ly_, ax_, ay_, zs_;
};

// Local components of the moment -f (x) l (compression positive), with z flipped downward:
// rr and theta-theta in the horizontal plane, zz unchanged by the flip, rz changes sign.
void add_moment(Source& src, const Frame& f, const dem::Vec3& force, const dem::Vec3& l, double weight) {
  const double et_x = -f.er_y, et_y = f.er_x;
  const double f_r = force.x * f.er_x + force.y * f.er_y, f_t = force.x * et_x + force.y * et_y;
  const double l_r = l.x * f.er_x + l.y * f.er_y, l_t = l.x * et_x + l.y * et_y;
  src.t_rr -= weight * f_r * l_r;
  src.t_tt -= weight * f_t * l_t;
  src.t_zz -= weight * force.z * l.z;
  // symmetric part of the (r, z) block, z flipped: -(-1) * (f_r l_z + f_z l_r) / 2
  src.t_rz += weight * 0.5 * (f_r * l.z + force.z * l_r);
}

std::vector<Source> build_sources(const dem::Snapshot& s, const CoarseGrainSpec& spec) {
  const Mapper map(s, spec);
  const Quadrature q = gauss_legendre(spec.segment_points);
  std::vector<Source> out;
  out.reserve(s.size() * 2 + s.contacts.size() * 2 * static_cast<std::size_t>(q.n));
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Frame f = map.frame(s.x[i], s.y[i], s.z[i]);
    Source src;
    src.r = f.r;
    src.z = f.z;
    src.mass = s.mass[i];
    src.volume = 4.0 / 3.0 * std::numbers::pi * s.radius[i] * s.radius[i] * s.radius[i];
    src.v_r = s.vx[i] * f.er_x + s.vy[i] * f.er_y;
    src.v_t = -s.vx[i] * f.er_y + s.vy[i] * f.er_x;
    src.v_z = -s.vz[i];
    out.push_back(src);
    Source kin;
    kin.r = f.r;
    kin.z = f.z;
    kin.kinetic = true;
    kin.t_rr = s.mass[i] * src.v_r * src.v_r;
    kin.t_tt = s.mass[i] * src.v_t * src.v_t;
    kin.t_zz = s.mass[i] * src.v_z * src.v_z;
    kin.t_rz = s.mass[i] * src.v_r * src.v_z;
    out.push_back(kin);
  }
  // Each contact: -f (x) (c - x_i) along x_i -> c and, for a pair, -f (x) (x_j' - c) along
  // c -> x_j' (x_j' the image of x_j nearest to x_i): together -f (x) (x_j' - x_i).
  auto spread = [&](const dem::Vec3& a, const dem::Vec3& l, const dem::Vec3& force) {
    for (int k = 0; k < q.n; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const dem::Vec3 at = a + q.s[ku] * l;
      const Frame f = map.frame(at.x, at.y, at.z);
      Source src;
      src.r = f.r;
      src.z = f.z;
      add_moment(src, f, force, l, q.w[ku]);
      out.push_back(src);
    }
  };
  for (const dem::SnapshotContact& c : s.contacts) {
    const dem::Vec3 xi{s.x[c.i], s.y[c.i], s.z[c.i]};
    const dem::Vec3 li = c.point - xi;
    spread(xi, li, c.force_on_i);
    if (c.j == dem::SnapshotContact::kFloor || c.j == dem::SnapshotContact::kCone) continue;
    const dem::Vec3 xj{xi.x + map.min_image_x(s.x[c.j] - xi.x), xi.y + map.min_image_y(s.y[c.j] - xi.y),
                       s.z[c.j]};
    spread(c.point, xj - c.point, c.force_on_i);
  }
  return out;
}

// Sources binned on a square grid of the r-z plane (cell = cutoff * w).
class Bins {
 public:
  Bins(const std::vector<Source>& src, double cell) : cell_(cell) {
    z0_ = std::numeric_limits<double>::infinity();
    double rmax = 0.0, zmax = -std::numeric_limits<double>::infinity();
    for (const Source& s : src) {
      z0_ = std::min(z0_, s.z);
      zmax = std::max(zmax, s.z);
      rmax = std::max(rmax, s.r);
    }
    if (src.empty()) { z0_ = 0.0; zmax = 0.0; }
    nr_ = static_cast<std::size_t>(rmax / cell_) + 1;
    nz_ = static_cast<std::size_t>((zmax - z0_) / cell_) + 1;
    start_.assign(nr_ * nz_ + 1, 0);
    std::vector<std::size_t> cell_of(src.size());
    for (std::size_t k = 0; k < src.size(); ++k) {
      cell_of[k] = index(cell_r(src[k].r), cell_z(src[k].z));
      ++start_[cell_of[k] + 1];
    }
    for (std::size_t c = 0; c < nr_ * nz_; ++c) start_[c + 1] += start_[c];
    order_.resize(src.size());
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < src.size(); ++k) order_[fill[cell_of[k]]++] = k;
  }
  template <class F>
  void for_near(double r, double z, F&& visit) const {
    const long cr = static_cast<long>(std::floor(r / cell_));
    const long cz = static_cast<long>(std::floor((z - z0_) / cell_));
    for (long a = cr - 1; a <= cr + 1; ++a) {
      if (a < 0 || a >= static_cast<long>(nr_)) continue;
      for (long b = cz - 1; b <= cz + 1; ++b) {
        if (b < 0 || b >= static_cast<long>(nz_)) continue;
        const std::size_t c = index(static_cast<std::size_t>(a), static_cast<std::size_t>(b));
        for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) visit(order_[k]);
      }
    }
  }

 private:
  std::size_t cell_r(double r) const { return std::min(nr_ - 1, static_cast<std::size_t>(r / cell_)); }
  std::size_t cell_z(double z) const {
    return std::min(nz_ - 1, static_cast<std::size_t>(std::max(0.0, (z - z0_) / cell_)));
  }
  std::size_t index(std::size_t a, std::size_t b) const { return a * nz_ + b; }
  double cell_ = 1.0, z0_ = 0.0;
  std::size_t nr_ = 1, nz_ = 1;
  std::vector<std::size_t> start_, order_;
};

}  // namespace

void validate(const CoarseGrainSpec& spec) {
  require_in_range("coarse-graining width w", spec.width, Range::positive(), 1e3, "mm");
  require_in_range("coarse-graining cutoff (multiple of w)", spec.cutoff, Range::closed(kMinCutoff, kMaxCutoff));
  require_in_range("Gauss-Legendre points per branch segment", static_cast<double>(spec.segment_points),
                   Range::closed(1.0, kMaxSegmentPoints));
}

CoarseGrainSpec spec_for(const dem::Snapshot& s, double width) {
  CoarseGrainSpec spec;
  spec.width = width;
  spec.axis_x = s.has_cone ? s.tip.x : 0.5 * s.width_x;
  spec.axis_y = s.has_cone ? s.tip.y : 0.5 * s.width_y;
  spec.surface_z = s.free_surface;
  return spec;
}

CgFields coarse_grain(const dem::Snapshot& s, const CoarseGrainSpec& spec, const std::vector<RzPoint>& points) {
  validate(spec);
  const std::vector<Source> src = build_sources(s, spec);
  const double w = spec.width, reach = spec.cutoff * w;
  const Bins bins(src, reach);
  const double norm = std::pow(2.0 * std::numbers::pi * w * w, -1.5);
  const double inv2w2 = 0.5 / (w * w), invw2 = 1.0 / (w * w);
  const std::size_t n = points.size();
  CgFields out;
  for (auto* v : {&out.packing_fraction, &out.density, &out.v_r, &out.v_theta, &out.v_z, &out.sigma_rr,
                  &out.sigma_zz, &out.sigma_tt, &out.sigma_rz, &out.kinetic_zz})
    v->assign(n, 0.0);
  // Points are independent: threads share the sources read-only (results do not depend on
  // the thread count).
#pragma omp parallel for schedule(dynamic, 64)
  for (std::size_t k = 0; k < n; ++k) {
    const double r = points[k].r, z = points[k].z;
    double rho = 0.0, nu = 0.0, pr = 0.0, pt = 0.0, pz = 0.0;
    double crr = 0.0, ctt = 0.0, czz = 0.0, crz = 0.0;   // contact
    double krr = 0.0, ktt = 0.0, kzz = 0.0, krz = 0.0;   // sum m v v phi
    bins.for_near(r, z, [&](std::size_t m) {
      const Source& q = src[m];
      const double d2 = (r - q.r) * (r - q.r) + (z - q.z) * (z - q.z);
      if (d2 > reach * reach) return;
      // Azimuthal moments of the 3D Gaussian: <phi>, <phi cos>, <phi sin^2>, <phi cos^2>.
      const double g = norm * std::exp(-d2 * inv2w2);
      const double x = r * q.r * invw2;
      const double k0 = g * detail::scaled_i0(x);
      const double kc = g * detail::scaled_i1(x);
      const double ks2 = g * detail::scaled_i1_over_x(x);
      const double kc2 = k0 - ks2;
      if (q.mass > 0.0) {
        rho += q.mass * k0;
        nu += q.volume * k0;
        pr += q.mass * kc * q.v_r;
        pt += q.mass * kc * q.v_t;
        pz += q.mass * k0 * q.v_z;
        return;
      }
      double& rr = q.kinetic ? krr : crr;
      double& tt = q.kinetic ? ktt : ctt;
      double& zz = q.kinetic ? kzz : czz;
      double& rz = q.kinetic ? krz : crz;
      rr += kc2 * q.t_rr + ks2 * q.t_tt;
      tt += ks2 * q.t_rr + kc2 * q.t_tt;
      zz += k0 * q.t_zz;
      rz += kc * q.t_rz;
    });
    out.packing_fraction[k] = nu;
    out.density[k] = rho;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double vr = rho > 0.0 ? pr / rho : nan, vt = rho > 0.0 ? pt / rho : nan,
                 vz = rho > 0.0 ? pz / rho : nan;
    out.v_r[k] = vr;
    out.v_theta[k] = vt;
    out.v_z[k] = vz;
    // Kinetic stress sum m v' v' phi = sum m v v phi - rho V V (as in Weinhart et al. 2012).
    const double kin_rr = rho > 0.0 ? krr - rho * vr * vr : 0.0;
    const double kin_tt = rho > 0.0 ? ktt - rho * vt * vt : 0.0;
    const double kin_zz = rho > 0.0 ? kzz - rho * vz * vz : 0.0;
    const double kin_rz = rho > 0.0 ? krz - rho * vr * vz : 0.0;
    out.sigma_rr[k] = crr + kin_rr;
    out.sigma_tt[k] = ctt + kin_tt;
    out.sigma_zz[k] = czz + kin_zz;
    out.sigma_rz[k] = crz + kin_rz;
    out.kinetic_zz[k] = kin_zz;
  }
  return out;
}

}  // namespace granpen::compare
