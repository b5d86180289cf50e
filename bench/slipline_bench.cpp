// Slip-line solver timings: the weightless circular punch from n = 50 to 1600 (nodes and cost
// grow as n^2: the fit is printed as BM_CircleTresca_BigO), the strip, the rough strip with
// weight, a stagnant-zone cone, the refinement study (n, 2n, 4n and Richardson) of the paper's
// cones, and the triangulation of the net.
// Run: build/bin/bench_slipline   (figures go to docs/performance.md, "Slip-line solver").
#include <benchmark/benchmark.h>

#include <cstdint>

#include "core/units.hpp"
#include "slipline/slipline.hpp"
#include "slipline/slipline_field.hpp"

namespace sl = granpen::slipline;

namespace {

sl::Problem punch(sl::Geometry g, double phi_deg, std::size_t n) {
  sl::Problem p;
  p.geometry = g;
  p.phi = phi_deg * granpen::kDegree;
  p.cohesion = phi_deg == 0.0 ? 1e4 : 0.0;
  p.surcharge = phi_deg == 0.0 ? 0.0 : 1e3;
  p.radius = 0.0429;
  p.n = n;
  return p;
}

void BM_CircleTresca(benchmark::State& state) {
  const auto p = punch(sl::Geometry::kCircle, 0.0, static_cast<std::size_t>(state.range(0)));
  std::size_t nodes = 0;
  for (auto _ : state) {
    const auto s = sl::solve(p);
    nodes = s.nodes.size();
    benchmark::DoNotOptimize(s.average_pressure);
  }
  state.SetComplexityN(static_cast<int64_t>(p.n));
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_CircleTresca)
    ->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Arg(800)->Arg(1600)
    ->Complexity(benchmark::oNSquared)
    ->Unit(benchmark::kMillisecond);

void BM_Circle30(benchmark::State& state) {
  const auto p = punch(sl::Geometry::kCircle, 30.0, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(sl::solve(p).average_pressure);
}
BENCHMARK(BM_Circle30)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_Strip30(benchmark::State& state) {
  const auto p = punch(sl::Geometry::kStrip, 30.0, static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(sl::solve(p).average_pressure);
}
BENCHMARK(BM_Strip30)->Arg(200)->Unit(benchmark::kMillisecond);

// Rough strip with weight (lambda = 1): the curved trapped zone, fan angle as a second unknown.
void BM_RoughStripWeight(benchmark::State& state) {
  auto p = punch(sl::Geometry::kStrip, 30.0, static_cast<std::size_t>(state.range(0)));
  p.base = sl::Base::kRough;
  p.unit_weight = p.surcharge / (2.0 * p.radius);
  for (auto _ : state) benchmark::DoNotOptimize(sl::solve(p).average_pressure);
}
BENCHMARK(BM_RoughStripWeight)->Arg(200)->Unit(benchmark::kMillisecond);

void BM_ConeStagnant(benchmark::State& state) {
  auto p = punch(sl::Geometry::kCone, 21.0, static_cast<std::size_t>(state.range(0)));
  p.half_angle = 60.0 * granpen::kDegree;
  p.wall_friction = 0.27;
  for (auto _ : state) benchmark::DoNotOptimize(sl::solve(p).average_pressure);
}
BENCHMARK(BM_ConeStagnant)->Arg(200)->Unit(benchmark::kMillisecond);

// The paper's cones (q = 1 kPa, c = 0, a = 28.6 mm): SPHERICAL (phi = 21 deg, mu_og = 0.27) and
// ANGULAR (phi = 30 deg, mu_og = 0.30), half-angle Theta; refinement study from n = 100.
void BM_ConeConvergence(benchmark::State& state) {
  const double phi = static_cast<double>(state.range(0));
  auto p = punch(sl::Geometry::kCone, phi, 100);
  p.radius = 0.0286;
  p.half_angle = static_cast<double>(state.range(1)) * granpen::kDegree;
  p.wall_friction = phi < 25.0 ? 0.27 : 0.30;
  for (auto _ : state) benchmark::DoNotOptimize(sl::convergence(p).richardson);
}
BENCHMARK(BM_ConeConvergence)
    ->Args({21, 15})
    ->Args({21, 60})
    ->Args({30, 15})
    ->Args({30, 30})
    ->Args({30, 60})
    ->Unit(benchmark::kMillisecond);

void BM_Triangulate(benchmark::State& state) {
  const auto s = sl::solve(punch(sl::Geometry::kCircle, 0.0, static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(sl::triangulate(s).mesh().triangles.size());
  state.SetComplexityN(static_cast<int64_t>(s.problem.n));
}
BENCHMARK(BM_Triangulate)
    ->Arg(50)->Arg(100)->Arg(200)->Arg(400)->Arg(800)
    ->Complexity(benchmark::oNSquared)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
