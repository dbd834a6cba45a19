// Hausdorff and discrete Fréchet on noisy figure eights of growing length (Google Benchmark).
//   build/bin/bench_curve_distance
// The plain Fréchet recurrence visits all n^2 cells; the thresholded one only the band near
// the optimal coupling.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "yolotag_eval/curve_distance.hpp"

namespace {

std::vector<Eigen::Vector3d> eight(std::size_t n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, noise);
  std::vector<Eigen::Vector3d> p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 2 * M_PI * static_cast<double>(i) / static_cast<double>(n - 1);
    const double dx = g(rng), dy = g(rng), dz = g(rng);
    p.emplace_back(2.8 + 1.8 * std::sin(s) + dx, 3.0 + 1.5 * std::sin(s) * std::cos(s) + dy, 0.95 + dz);
  }
  return p;
}

void BM_Frechet(benchmark::State& state) {
  const auto a = eight(static_cast<std::size_t>(state.range(0)), 0.02, 1);
  const auto b = eight(static_cast<std::size_t>(state.range(0)), 0.02, 2);
  for (auto _ : state) benchmark::DoNotOptimize(yolotag::eval::discrete_frechet(a, b));
  state.SetComplexityN(state.range(0));
}

void BM_FrechetPlain(benchmark::State& state) {
  const auto a = eight(static_cast<std::size_t>(state.range(0)), 0.02, 1);
  const auto b = eight(static_cast<std::size_t>(state.range(0)), 0.02, 2);
  for (auto _ : state) benchmark::DoNotOptimize(yolotag::eval::discrete_frechet_plain(a, b));
  state.counters["cells/s"] = benchmark::Counter(static_cast<double>(state.range(0)) * static_cast<double>(state.range(0)),
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Hausdorff(benchmark::State& state) {
  const auto a = eight(static_cast<std::size_t>(state.range(0)), 0.02, 1);
  const auto b = eight(static_cast<std::size_t>(state.range(0)), 0.02, 2);
  for (auto _ : state) benchmark::DoNotOptimize(yolotag::eval::hausdorff(a, b));
}

}  // namespace

BENCHMARK(BM_Frechet)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FrechetPlain)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Hausdorff)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
