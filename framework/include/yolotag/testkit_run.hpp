#pragma once
// Whole-pipeline runs inside a test (beside PluginHarness, which runs one stage): a pipeline run
// through the runtime with what its stages print captured (a detector's counts at close, for
// instance). Score its csv output as yolotag-eval does (cli/eval: read_trajectory_file, evaluate).
//
//   const auto run = yolotag::testkit::run_capturing_log(config);
//   EXPECT_EQ(run.stats.error, "");
//   EXPECT_NE(run.log.find("tracking:"), std::string::npos);

#include <string>

#include "yolotag/pipeline_config.hpp"
#include "yolotag/run_stats.hpp"
#include "yolotag/runner.hpp"

namespace yolotag::testkit {

struct CapturedRun {
  RunStats stats;
  std::string log;  // everything written to std::cerr during the run
};

// Runs `config`, std::cerr captured for the duration (restored also when the run throws).
CapturedRun run_capturing_log(const PipelineConfig& config, const RunOptions& options = {});

}  // namespace yolotag::testkit
