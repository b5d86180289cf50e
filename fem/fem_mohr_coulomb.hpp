#pragma once
// Mohr-Coulomb elasto-plasticity (c, phi, dilation angle psi; phi = 0 is Tresca) for the
// finite-element cross-check: the implicit return map in principal-stress space onto the main
// plane, the two edges and the apex, and the algorithmic (consistent) tangent. Stress vectors
// (rr, zz, tt, rz), tension positive, tt a principal direction (plane strain, axial symmetry).
// de Souza Neto, Peric & Owen (2008), section 8.2; Clausen, Damkilde & Andersen (2007).
#include "fem/fem_element.hpp"

namespace granpen::fem {

/// Material constants, SI (angles in radians).
struct MohrCoulomb {
  double youngs_modulus = 0.0;  // E [Pa]
  double poisson_ratio = 0.0;   // nu
  double cohesion = 0.0;        // c [Pa]
  double phi = 0.0;             // friction angle, [0, 60 deg)
  double psi = 0.0;             // dilation angle, [0, phi]
};

/// Throws InputError naming the parameter out of its range.
void validate(const MohrCoulomb& m);

/// Where the return map put the stress.
enum class ReturnRegion : int {
  kElastic = 0,
  kPlane = 1,       // main plane: sigma_1 > sigma_2 > sigma_3
  kEdgeUpper = 2,   // edge sigma_1 = sigma_2 (triaxial extension in this sign convention)
  kEdgeLower = 3,   // edge sigma_2 = sigma_3 (triaxial compression)
  kApex = 4         // sigma_1 = sigma_2 = sigma_3 = c cot(phi)
};
const char* region_name(ReturnRegion region);

/// Yield function phi(sigma) = (s1 - s3) + (s1 + s3) sin(phi) - 2 c cos(phi) of the principal
/// stresses sorted s1 >= s2 >= s3 [Pa]. Eq. (6.114), de Souza Neto et al. (2008).
double yield_function(const MohrCoulomb& m, const Vec4& stress);

/// Principal stresses of a (rr, zz, tt, rz) stress, sorted descending.
std::array<double, 3> principal_stresses(const Vec4& stress);

struct ReturnResult {
  Vec4 stress = Vec4::Zero();
  ReturnRegion region = ReturnRegion::kElastic;
  double plastic_multiplier = 0.0;  // sum of the increments of the active surfaces
};

/// The return map of an elastic trial stress.
ReturnResult return_map(const MohrCoulomb& m, const Vec4& trial);

/// d(stress)/d(trial stress) of `return_map` at `trial` in closed form: the principal-space
/// projection of the active region (plane: I - D g n^T / (n . D g); edge: the same with the two
/// active surfaces; apex: 0) plus the rotation of the in-plane principal directions, whose
/// shear component scales by (s_a - s_b) / (s_a,trial - s_b,trial). The consistent tangent is
/// this times the elastic matrix. de Souza Neto et al. (2008), sections 8.1.2 and 8.2.
Mat4 return_map_derivative(const MohrCoulomb& m, const Vec4& trial);

/// The same derivative by central differences of the map (relative step 1e-7): a check.
Mat4 return_map_derivative_numerical(const MohrCoulomb& m, const Vec4& trial);

}  // namespace granpen::fem
