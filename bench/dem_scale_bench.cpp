// Scale benchmark of the DEM engine: a loose random layer of N grains (the shared LIGGGHTS
// case's sizes and contact model: Hertz + tangential history + epsd3) in a periodic box whose
// width grows with N (insertion solid fraction 0.3 below 40 mm), falling under gravity; times
// `kSteps` steps after the first neighbour build. Counters: particle-steps/s, ns per
// particle-step, state bytes per particle. Peak RSS per particle: bench/dem_scale.sh runs each
// size in its own process under /usr/bin/time -v.
//   build/bench/bench_dem_scale --benchmark_filter='BM_DemScale/100000/1'
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <cmath>
#include <numbers>
#include <string>

#include "dem/case.hpp"
#include "dem/system.hpp"
#include "dem/workflow.hpp"

namespace {

constexpr int kSteps = 300;
constexpr double kHeight = 0.040;   // [m] insertion height
constexpr double kFraction = 0.30;  // insertion solid fraction

void BM_DemScale(benchmark::State& state) {
  using namespace granpen::dem;
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  DemCase c = load_case(std::filesystem::path(__FILE__).parent_path().parent_path() / "cases/dem/liggghts_bench.toml");
  double mean_volume = 0.0, wsum = 0.0;
  for (std::size_t k = 0; k < c.particles.diameters.size(); ++k) {
    mean_volume += c.particles.mix_ratio[k] * std::numbers::pi / 6.0 * std::pow(c.particles.diameters[k], 3);
    wsum += c.particles.mix_ratio[k];
  }
  mean_volume /= wsum;
  const double width = std::sqrt(static_cast<double>(n) * mean_volume / (kFraction * kHeight));
  c.box.width_x = c.box.width_y = width;
  Particles p = random_insertion(c, n, kHeight, 12345);
  System sys(system_config(c, threads), material_model(c), std::move(p));
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < kSteps; ++s) sys.step();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(seconds);
  }
  const double ps = static_cast<double>(sys.particles().size()) * kSteps;
  state.counters["particles"] = static_cast<double>(sys.particles().size());
  state.counters["particle_steps_per_s"] = ps / seconds;
  state.counters["ns_per_particle_step"] = 1e9 * seconds / ps;
  state.counters["state_B_per_particle"] =
      static_cast<double>(sys.memory_bytes()) / static_cast<double>(sys.particles().size());
  state.counters["rebuilds"] = static_cast<double>(sys.rebuilds());
  state.counters["pairs_per_particle"] =
      static_cast<double>(sys.pair_count()) / static_cast<double>(sys.particles().size());
}

BENCHMARK(BM_DemScale)
    ->ArgsProduct({{10000, 100000, 1000000}, {1, 2}})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
