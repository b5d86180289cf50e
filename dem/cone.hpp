#pragma once
// The rigid cone intruder: tip pointing down, half-angle Theta, base radius R, optional
// cylindrical shaft of radius R closed by a flat cap. Exact (analytic) distance from a sphere
// centre to the solid of revolution: the profile in the (rho, s) half-plane is the polyline
// tip (0, 0) -> rim (R, h) -> shaft top (R, h + L) -> cap centre (0, h + L), h = R / tan Theta.
#include "dem/vec3.hpp"

namespace granpen::dem {

enum class ConeFeature { kTip, kFace, kRim, kShaft, kTopEdge, kCap };

struct ConeGeometry {
  double half_angle = 0.0;    // Theta [rad]
  double radius = 0.0;        // R [m]
  double shaft_length = 0.0;  // L [m]
  [[nodiscard]] double height() const;  // h = R / tan Theta
  [[nodiscard]] double top() const { return height() + shaft_length; }
};

struct ConeDistance {
  double distance = 0.0;  // signed: > 0 outside the solid, < 0 inside
  Vec3 normal;            // unit outward normal at the closest surface point (towards the centre)
  Vec3 point;             // closest surface point
  ConeFeature feature = ConeFeature::kFace;
};

/// Closest point of the cone surface to `centre`, cone tip at `tip`, axis +z.
ConeDistance cone_distance(const ConeGeometry& g, const Vec3& tip, const Vec3& centre);

/// Volume of the cone below the plane at height `depth` above the tip (pi/3 z^3 tan^2 Theta
/// until the rim), for checks of displaced volume.
double cone_volume_below(const ConeGeometry& g, double depth);

}  // namespace granpen::dem
