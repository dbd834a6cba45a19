#include "yolotag/testkit_run.hpp"

#include <iostream>
#include <sstream>

namespace yolotag::testkit {

CapturedRun run_capturing_log(const PipelineConfig& config, const RunOptions& options) {
  std::ostringstream log;
  std::streambuf* saved = std::cerr.rdbuf(log.rdbuf());
  CapturedRun out;
  try {
    out.stats = run_pipeline(config, options);
  } catch (...) {
    std::cerr.rdbuf(saved);
    throw;
  }
  std::cerr.rdbuf(saved);
  out.log = log.str();
  return out;
}

}  // namespace yolotag::testkit
