#pragma once
// The parameters every part of granpen shares, declared once (name, unit, range, help), so a
// cone's half-angle is checked and described the same way in `model`, `invert`, `field` and `dem`.
#include "core/schema.hpp"

namespace granpen::params {

inline constexpr double kMaxFrictionAngle = 60.0 * kDegree;  // steeper than any granular material
inline constexpr double kRightAngle = 90.0 * kDegree;
inline constexpr double kMaxIntruderSize = 1.0e3;  // [m]: a kilometre, beyond any cone or footing

inline const ParamSpec kHalfAngle{"half_angle", "half-angle Theta", Dimension::kAngle, "deg",
                                  Range::open(0.0, kRightAngle), std::nullopt,
                                  "cone half-angle at the tip"};
inline const ParamSpec kRadius{"radius", "radius R", Dimension::kLength, "m",
                               Range::open_closed(0.0, kMaxIntruderSize), std::nullopt,
                               "cone (or punch) radius"};
inline const ParamSpec kCohesion{"cohesion", "cohesion C", Dimension::kPressure, "Pa",
                                 Range::non_negative(), 0.0,
                                 "cohesion C' (the attraction stress C of Eq. 6)"};
inline const ParamSpec kFrictionAngle{"friction_angle", "friction angle phi", Dimension::kAngle,
                                      "deg", Range::open_closed(0.0, kMaxFrictionAngle),
                                      std::nullopt, "internal friction angle"};
inline const ParamSpec kPackingFraction{"packing_fraction", "packing fraction psi",
                                        Dimension::kDimensionless, "", Range::open(0.0, 1.0),
                                        std::nullopt, "solid volume fraction of the layer"};
inline const ParamSpec kDensity{"density", "grain density rho_g", Dimension::kDensity, "kg/m3",
                                Range::positive(), std::nullopt, "density of the grains"};
inline const ParamSpec kGravity{"gravity", "gravity g", Dimension::kAcceleration, "m/s2",
                                Range::positive(), kPaperGravity,
                                "gravitational acceleration (the paper uses 9.8)"};
inline const ParamSpec kDepthMax{"depth_max", "maximum depth", Dimension::kLength, "m",
                                 Range::open_closed(0.0, kMaxIntruderSize), std::nullopt,
                                 "deepest tip depth of the curve (default: full burial)"};

}  // namespace granpen::params
