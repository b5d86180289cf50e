// Speed of the WG-MALT closed form: K_phi at full accuracy, uncached and adaptive, and a
// 10 000-point force-depth curve. Run: build/bin/bench_wg_malt
#include <benchmark/benchmark.h>

#include "core/units.hpp"
#include "closedform/wg_malt.hpp"

namespace {

using namespace granpen;

void BM_KphiUncached(benchmark::State& state) {
  double phi = 30.0 * kDegree;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wgmalt::K_phi_uncached(phi));
    phi += 1e-9;  // defeat any memoisation
  }
}
BENCHMARK(BM_KphiUncached)->Unit(benchmark::kMicrosecond);

void BM_KphiAdaptive(benchmark::State& state) {
  double phi = 30.0 * kDegree;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wgmalt::K_phi_adaptive(phi));
    phi += 1e-9;
  }
}
BENCHMARK(BM_KphiAdaptive)->Unit(benchmark::kMicrosecond);

void BM_Curve10k(benchmark::State& state) {
  const wgmalt::Cone cone{30.0 * kDegree, 28.6e-3};
  const wgmalt::Layer layer{30.0 * kDegree, 2500.0, 0.6, 2100.0, kPaperGravity};
  constexpr int kPoints = 10'000;
  const double h = wgmalt::burial_depth(cone);
  for (auto _ : state) {
    const wgmalt::Coefficients k = wgmalt::coefficients(cone, layer);  // K_phi cached after the first
    double sum = 0.0;
    for (int i = 1; i <= kPoints; ++i)
      sum += wgmalt::forces(k, layer, wgmalt::penetration(cone, h * i / kPoints)).F_wet;
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_Curve10k)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
