// Prints K_phi, K_c and f(Theta) of the WG-MALT closed form at phi = 30 deg (Theta = 30 deg) and
// the version, with every significant digit: the install test compares them with the library's.
#include <cstdio>
#include <numbers>

#include "core/version.hpp"
#include "closedform/wg_malt.hpp"

int main() {
  const double phi = 30.0 * std::numbers::pi / 180.0;
  std::printf("granpen %s\n", granpen::kVersion);
  std::printf("K_phi %.17g\n", granpen::wgmalt::K_phi(phi));
  std::printf("K_c %.17g\n", granpen::wgmalt::K_c(phi));
  std::printf("f_theta %.17g\n", granpen::wgmalt::f_theta(phi, phi));
  return 0;
}
