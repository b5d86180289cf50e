#pragma once
// Element-level finite-element physics of the cross-check, free of any solver library: the
// stress update at a Gauss point (initial geostatic stress + elastic trial + Mohr-Coulomb return
// map) and the internal force vector and consistent tangent of one 6-node triangle.
#include <array>
#include <span>

#include "fem/fem_element.hpp"
#include "fem/fem_mohr_coulomb.hpp"

namespace granpen::fem {

/// The in-situ stress before loading: sigma_zz = -(q + gamma |z|) below the surface z = 0,
/// sigma_rr = sigma_tt = K0 sigma_zz, no shear (tension positive). In equilibrium with the unit
/// weight gamma and the surcharge q on the surface.
struct InitialStress {
  double surcharge = 0.0;    // q [Pa]
  double unit_weight = 0.0;  // gamma [N/m^3]
  double k0 = 1.0;           // lateral earth pressure coefficient
  [[nodiscard]] Vec4 at(double z) const;
};

/// State of one Gauss point after an update.
struct PointState {
  Vec4 stress = Vec4::Zero();
  Vec4 plastic_strain = Vec4::Zero();  // engineering shear in component 3
  ReturnRegion region = ReturnRegion::kElastic;
};

/// Stress update: trial = sigma0 + D (strain - committed plastic strain), then the return map.
/// `tangent`, if given, receives the consistent tangent d(stress)/d(strain).
PointState update_point(const MohrCoulomb& m, const Mat4& D, const Vec4& initial_stress,
                        const Vec4& strain, const Vec4& committed_plastic_strain,
                        Mat4* tangent);

/// Equivalent plastic strain sqrt(2/3 e:e) of a plastic strain vector (engineering shear).
double equivalent_plastic_strain(const Vec4& plastic_strain);

/// One element: internal force f = sum B^T sigma dV and (if K is given) the tangent
/// K = sum B^T C B dV at the element displacement `ue`. `committed` holds the plastic strain of
/// each Gauss point of the rule; `states`, if non-empty, receives the updated states.
struct ElementInput {
  std::array<mesh::Point, 6> x{};
  Symmetry symmetry = Symmetry::kPlaneStrain;
  std::span<const GaussPoint> rule;
  const MohrCoulomb* material = nullptr;
  const Mat4* elastic = nullptr;
  InitialStress initial;
};
void element_response(const ElementInput& in, const Vec12& ue, std::span<const Vec4> committed,
                      Vec12& f, Mat12* K, std::span<PointState> states);

/// Consistent nodal loads of a body force (0, -gamma) on an element (adds to f_ext).
void element_weight(const ElementInput& in, Vec12& f_ext);

/// Consistent nodal loads of a uniform pressure q on a straight 3-node edge of the surface
/// z = 0 (downward traction -q); `r` holds the r of the end, mid and end nodes. Returns the
/// z-loads of the three nodes (axial symmetry: over the full revolution).
std::array<double, 3> surface_pressure_loads(const std::array<double, 3>& r, double q,
                                             Symmetry symmetry);

}  // namespace granpen::fem
