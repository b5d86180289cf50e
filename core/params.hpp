#pragma once
// The parameters every part of granpen shares, declared once (name, unit, range, help), so a
// cone's half-angle is checked and described the same way in `model`, `invert`, `field` and `dem`.
#include "core/schema.hpp"

namespace granpen::usual {
// The physical ranges of the problem (SI), declared beside the parameters (ParamSpec::usual):
// a value outside is used but warned about, e.g. a cone radius of 28.6 m. Generous on purpose.
inline const Range kConeSize = Range::closed(1.0e-4, 1.0);       // 0.1 mm - 1 m: cones, tip depths
inline const Range kFootingSize = Range::closed(1.0e-4, 100.0);  // 0.1 mm - 100 m: punches, meshes
inline const Range kGrainSize = Range::closed(1.0e-5, 0.1);      // 10 um - 10 cm
inline const Range kBoxSize = Range::closed(1.0e-3, 1.0);        // 1 mm - 1 m: DEM boxes
inline const Range kConeAngle = Range::closed(1.0 * kDegree, 89.0 * kDegree);
inline const Range kFrictionAngle = Range::closed(1.0 * kDegree, 60.0 * kDegree);
inline const Range kStress = {0.0, 1.0e7, Bound::kNone, Bound::kClosed};      // below 10 MPa
inline const Range kModulus = Range::closed(1.0e3, 1.0e12);      // 1 kPa - 1000 GPa
inline const Range kGrainDensity = Range::closed(100.0, 25000.0);
inline const Range kGravity = Range::closed(0.01, 1000.0);       // up to a 100 g centrifuge
inline const Range kUnitWeight = {0.0, 1.0e6, Bound::kNone, Bound::kClosed};  // below 1000 kN/m3
inline const Range kSpeed = Range::closed(1.0e-6, 10.0);          // 1 um/s - 10 m/s
inline const Range kTimeStep = Range::closed(1.0e-9, 1.0e-3);
}  // namespace granpen::usual

namespace granpen::params {

inline constexpr double kMaxFrictionAngle = 60.0 * kDegree;  // steeper than any granular material
inline constexpr double kRightAngle = 90.0 * kDegree;
inline constexpr double kMaxIntruderSize = 1.0e3;  // [m]: a kilometre, beyond any cone or footing

inline const ParamSpec kHalfAngle{"half_angle", "half-angle Theta", Dimension::kAngle, "deg",
                                  Range::open(0.0, kRightAngle), std::nullopt,
                                  "cone half-angle at the tip",
    usual::kConeAngle};
inline const ParamSpec kRadius{"radius", "radius R", Dimension::kLength, "m",
                               Range::open_closed(0.0, kMaxIntruderSize), std::nullopt,
                               "cone (or punch) radius",
    usual::kConeSize};
inline const ParamSpec kCohesion{"cohesion", "cohesion C", Dimension::kPressure, "Pa",
                                 Range::non_negative(), 0.0,
                                 "cohesion C' (the attraction stress C of Eq. 6)",
    usual::kStress};
inline const ParamSpec kFrictionAngle{"friction_angle", "friction angle phi", Dimension::kAngle,
                                      "deg", Range::open_closed(0.0, kMaxFrictionAngle),
                                      std::nullopt, "internal friction angle",
    usual::kFrictionAngle};
inline const ParamSpec kPackingFraction{"packing_fraction", "packing fraction psi",
                                        Dimension::kDimensionless, "", Range::open(0.0, 1.0),
                                        std::nullopt, "solid volume fraction of the layer"};
inline const ParamSpec kDensity{"density", "grain density rho_g", Dimension::kDensity, "kg/m3",
                                Range::positive(), std::nullopt, "density of the grains",
    usual::kGrainDensity};
inline const ParamSpec kGravity{"gravity", "gravity g", Dimension::kAcceleration, "m/s2",
                                Range::positive(), kPaperGravity,
                                "gravitational acceleration (the paper uses 9.8)",
    usual::kGravity};
inline const ParamSpec kDepthMax{"depth_max", "maximum depth", Dimension::kLength, "m",
                                 Range::open_closed(0.0, kMaxIntruderSize), std::nullopt,
                                 "deepest tip depth of the curve (default: full burial)",
    usual::kConeSize};

}  // namespace granpen::params
