// Runner overhead per frame: a pipeline of trivial stages (8x8 image, one fake detection, a pose
// from the timestamp, the none filter, a sink that only counts), so what is measured is the
// runtime itself — queues, thread hand-offs, timing and bookkeeping. Goal: <= 20 us per frame.
//   build/bin/bench_runner_overhead [--benchmark_repetitions=5]
#include <benchmark/benchmark.h>

#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"

namespace {
using namespace yolotag;

const PluginRegistry& registry() {
  static const PluginRegistry r = [] {
    PluginRegistry reg;
    reg.scan(PluginRegistry::search_path({TEST_PLUGIN_DIR}));
    return reg;
  }();
  return r;
}

void run(benchmark::State& state, const std::string& yaml) {
  const std::int64_t frames = state.range(0);
  const PipelineConfig config = load_pipeline_text(
      yaml, "bench.yaml", std::filesystem::current_path(),
      {Override::parse("source.count=" + std::to_string(frames))}, registry());
  double total_s = 0;
  for (auto _ : state) {
    const RunStats stats = run_pipeline(config, RunOptions{});
    if (stats.frames != std::uint64_t(frames)) state.SkipWithError("frames lost");
    total_s += stats.wall_s;
    state.SetIterationTime(stats.wall_s);
  }
  state.counters["us_per_frame"] = 1e6 * total_s / (double(frames) * state.iterations());
  state.SetItemsProcessed(state.iterations() * frames);
}

void BM_FullChainOfTrivialStages(benchmark::State& state) {
  run(state,
      "map: " YOLOTAG_MAP "\n"
      "source: {plugin: test_source, ground_truth: false}\n"
      "detector: {plugin: test_detector}\n"
      "solver: {plugin: test_solver}\n"
      "filter: {plugin: none}\n"
      "sinks: [{plugin: test_null_sink}]\n");
}
void BM_SourceToSink(benchmark::State& state) {
  run(state, "source: {plugin: test_source, ground_truth: false}\nsinks: [{plugin: test_null_sink}]\n");
}

}  // namespace

BENCHMARK(BM_FullChainOfTrivialStages)->Arg(20000)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SourceToSink)->Arg(20000)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
