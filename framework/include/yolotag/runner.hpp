#pragma once
// Runs a validated pipeline. Each stage runs on its own thread; bounded queues connect them.
// Offline sources are lossless and deterministic; a live source's queue keeps only the
// newest frame. End of input, a stop request and a stage error all end the same way: the
// source stops, every frame already produced flows through the remaining stages, and every
// sink is closed (flushed).

#include <atomic>
#include <cstddef>
#include <ostream>

#include "yolotag/pipeline_config.hpp"
#include "yolotag/run_stats.hpp"

namespace yolotag {

struct RunOptions {
  const std::atomic<bool>* stop = nullptr;  // set it (from a signal handler) to end the run
  std::ostream* progress = nullptr;         // progress line target; nullptr: none
  std::size_t queue_capacity = 8;           // frames between two offline stages
};

// Creates and configures every stage (sinks first, so that no device opens before the outputs
// are ready; then the source, whose own calibration, if any, the later stages get), then runs.
// Throws ConfigError when a stage rejects its configuration; a failure while running is
// reported in RunStats::error instead, after everything produced before it reached the sinks.
RunStats run_pipeline(const PipelineConfig& config, const RunOptions& options);

}  // namespace yolotag
