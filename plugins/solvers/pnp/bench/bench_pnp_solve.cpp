// Time of one solve (Google Benchmark): epnp and ippe on projected noisy corners, with all
// eight markers, one marker, and eight with one wrong-id outlier (the consensus path).
//   build/bin/bench_pnp_solve

#include <benchmark/benchmark.h>

#include <random>

#include "yolotag/pnp/test_scene.hpp"

namespace {

void run(benchmark::State& state, const char* solver, int markers, bool outlier) {
  yolotag::testkit::PluginHarness h(std::string("plugin: ") + solver, yolotag::PluginKind::kSolver,
                                    scene::options());
  std::mt19937 rng(1);
  auto dets = scene::project(*scene::wall(), *scene::camera(), scene::body(2.84, 3.0, 0.95, 90), scene::mount(),
                             0.3, rng);
  dets.resize(static_cast<std::size_t>(markers));
  if (outlier) dets[2].id = dets[2].id == 8 ? 1 : dets[2].id + 1;
  yolotag::Frame f;
  for (auto _ : state) {
    f.t += 1.0 / 30;
    auto p = h.solve(f, dets);
    benchmark::DoNotOptimize(p);
    if (!p.valid) state.SkipWithError(p.reason.c_str());
  }
}

}  // namespace

BENCHMARK_CAPTURE(run, epnp_8_markers, "epnp", 8, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(run, ippe_8_markers, "ippe", 8, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(run, epnp_1_marker, "epnp", 1, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(run, ippe_1_marker, "ippe", 1, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(run, epnp_8_one_outlier, "epnp", 8, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(run, ippe_8_one_outlier, "ippe", 8, true)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
