#pragma once
// Axisymmetric coarse graining of a DEM snapshot around the cone axis: packing fraction,
// density, velocity (v_r, v_theta, v_z) and the stress tensor in r-z-theta components (contact
// part from the branch vectors through the contact points, plus the kinetic part), evaluated
// at any set of points of the r-z half plane (the slip-line net's nodes, a regular grid).
//
// Method (docs/fields.md): the 3D coarse-graining function is a Gaussian of standard deviation
// w (Goldhirsch 2010; Weinhart, Thornton, Luding & Bokhove 2012); the fields are its exact
// azimuthal average about the axis, so each grain contributes as a ring. For a source at
// (r_s, z_s) and a field point (r, z) the azimuthal moments are closed forms in the modified
// Bessel functions I0, I1 of x = r r_s / w^2. Contact stresses are spread along the two branch
// segments centre -> contact point -> other centre (wall contacts: centre -> contact point), so
// that the volume integral of the stress is exactly -sum f (x) l (compression positive).
//
// Frame: r is the distance from the axis (minimum image in the periodic box), z is the depth
// below the initial free surface (downward, as in the slip-line solver), v_z > 0 downward,
// stresses compression positive, tau_rz in this (r, z-down) frame.
#include <cstddef>
#include <vector>

#include "dem/snapshot.hpp"

namespace granpen::compare {

/// Multiple of w beyond which a source is skipped (in the r-z plane). The 3D Gaussian mass
/// beyond 4 w is 1.1e-3 of the total (chi distribution with 3 degrees of freedom).
inline constexpr double kDefaultCutoff = 4.0;

struct CoarseGrainSpec {
  double width = 0.0;           // w: standard deviation of the 3D Gaussian [m]
  double cutoff = kDefaultCutoff;
  double axis_x = 0.0, axis_y = 0.0;  // the axis (the cone tip's x, y) [m]
  double surface_z = 0.0;       // height of the initial free surface: depth = surface_z - z [m]
  int segment_points = 3;       // Gauss-Legendre points per branch segment (1..3)
};

/// A point of the r-z half plane: r >= 0 from the axis, z depth (downward) [m].
struct RzPoint {
  double r = 0.0;
  double z = 0.0;
};

/// Coarse-grained fields, one value per evaluation point. Velocities are NaN where the
/// density vanishes (no grain within the cutoff).
struct CgFields {
  std::vector<double> packing_fraction;  // sum V_i phi [-]
  std::vector<double> density;           // sum m_i phi [kg/m^3]
  std::vector<double> v_r, v_theta, v_z;  // momentum / density [m/s]
  // Total stress (contact + kinetic) [Pa], compression positive.
  std::vector<double> sigma_rr, sigma_zz, sigma_tt, sigma_rz;
  std::vector<double> kinetic_zz;        // kinetic part of sigma_zz alone [Pa]
  [[nodiscard]] std::size_t size() const { return density.size(); }
};

/// Checks the spec (w > 0, cutoff in [2, 10], segment points in [1, 3]); throws InputError.
void validate(const CoarseGrainSpec& spec);

/// The spec for a snapshot: axis through the cone tip (the box centre without a cone), depth
/// from the snapshot's free surface, width w.
CoarseGrainSpec spec_for(const dem::Snapshot& s, double width);

/// Coarse-grained fields of `s` at `points`.
CgFields coarse_grain(const dem::Snapshot& s, const CoarseGrainSpec& spec,
                      const std::vector<RzPoint>& points);

namespace detail {
/// e^-x I0(x) and e^-x I1(x) for x >= 0 by the polynomial approximations 9.8.1-9.8.4 of
/// Abramowitz & Stegun (1964) (relative error below 1e-6, checked against std::cyl_bessel_i
/// in tests/compare/coarse_grain_test.cpp), and e^-x I1(x) / x (-> 1/2 at x = 0).
double scaled_i0(double x);
double scaled_i1(double x);
double scaled_i1_over_x(double x);
}  // namespace detail

}  // namespace granpen::compare
