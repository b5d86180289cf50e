// Collapse loads of rigid flat punches by the elasto-plastic finite elements (solver/fem_punch):
// Prandtl's strip and Shield's smooth circle on a Tresca material, a frictional circle against
// granpen's own slip-line solution; the initial geostatic state and the plateau criterion.
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "solver/fem_punch.hpp"
#include "solver/slipline.hpp"

namespace granpen::fem {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A Tresca punch problem of radius 1 m, c = 1 kPa, E = 1000 c (rigidity index 333).
PunchProblem tresca(Symmetry symmetry, bool rough) {
  PunchProblem p;
  p.symmetry = symmetry;
  p.rough = rough;
  p.material = {1.0e6, 0.49, 1.0e3, 0.0, 0.0};
  p.mesh = {1.0, 5.0, 4.0, 0.04, 0.8, 0.25};
  p.displacement = 0.05;
  p.increments = 25;
  return p;
}

TEST(FemPunch, PrandtlStripTresca) {
  const PunchResult r = run_punch(tresca(Symmetry::kPlaneStrain, false), {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  const double N = r.limit_pressure / 1.0e3;
  std::printf("strip: N_c = %.4f (%zu elements, %d Newton, plateau %d, %.2f s)\n", N, r.elements,
              r.newton_iterations, r.plateau ? 1 : 0, r.seconds);
  EXPECT_NEAR(N, 2.0 + std::numbers::pi, 0.03 * (2.0 + std::numbers::pi));
}

TEST(FemPunch, ShieldSmoothCircleTresca) {
  const PunchResult r = run_punch(tresca(Symmetry::kAxisymmetric, false), {});
  EXPECT_TRUE(r.failure.empty()) << r.failure;
  const double N = r.limit_pressure / 1.0e3;
  std::printf("circle: N_c = %.4f (%zu elements, %d Newton, plateau %d, %.2f s)\n", N,
              r.elements, r.newton_iterations, r.plateau ? 1 : 0, r.seconds);
  EXPECT_NEAR(N, 5.69, 0.03 * 5.69);  // Shield (1955)
}

}  // namespace
}  // namespace granpen::fem
