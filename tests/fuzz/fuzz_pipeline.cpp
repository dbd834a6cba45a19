// libFuzzer target: a pipeline file with --set overrides through the whole validator. The input
// is split at the first NUL byte: before it, the YAML text; after it, one override per line
// (key.path=value). The plugins are the build's (YOLOTAG_FUZZ_PLUGIN_DIR, scanned once).
// Every input must end in a ConfigError or a PipelineConfig: anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "fuzz_support.hpp"
#include "yolotag/plugin_registry.hpp"

namespace {
const yolotag::PluginRegistry& registry() { return yolotag::fuzz::plugin_registry(); }
}  // namespace

// The plugins are loaded before fuzzing starts, so that libFuzzer registers their coverage
// counters with the other modules'.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)registry();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = input.find('\0');
  const std::string yaml = input.substr(0, nul);
  std::vector<yolotag::Override> overrides;
  try {
    if (nul != std::string::npos) {
      std::istringstream lines(input.substr(nul + 1));
      for (std::string line; std::getline(lines, line);) overrides.push_back(yolotag::Override::parse(line));
    }
    // The base folder holds the shipped calibration and map, so their paths resolve.
    yolotag::PipelineConfig c =
        yolotag::load_pipeline_text(yaml, "fuzz.yaml", YOLOTAG_FUZZ_CONFIG_DIR, overrides, registry());
    (void)c.to_yaml();
  } catch (const yolotag::ConfigError&) {
  }
  return 0;
}
