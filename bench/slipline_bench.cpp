// Slip-line solver timings: the weightless circular punch (the issue asks for n = 200 in well
// under a second), the strip, the rough strip with weight, a stagnant-zone cone, and the
// triangulation of the net.
// Run: build/bin/bench_slipline   (figures go to docs/performance.md, "Slip-line solver").
#include <benchmark/benchmark.h>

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
  for (auto _ : state) benchmark::DoNotOptimize(sl::solve(p).average_pressure);
}
BENCHMARK(BM_CircleTresca)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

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

void BM_Triangulate(benchmark::State& state) {
  const auto s = sl::solve(punch(sl::Geometry::kCircle, 0.0, static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(sl::triangulate(s).mesh().triangles.size());
}
BENCHMARK(BM_Triangulate)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
