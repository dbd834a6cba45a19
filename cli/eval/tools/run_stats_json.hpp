#pragma once
// Reading the statistics file yolotag-run writes with --stats-json:
//   {"frames": N, "fps": F, "wall_s": W, "stages": {...}, ...}
// "stages" may be an object keyed by stage name or an array of objects with a "stage" key;
// fields a version of the runtime does not write (or writes as null) read as NaN. Parsed with
// nlohmann-json (the common io library).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace yolotag::eval {

struct StageTiming {
  std::string stage, plugin;
  double items = 0;
  double median_ms = 0, p95_ms = 0, mean_ms = 0, max_ms = 0;
};

struct RunStatsSummary {
  double frames = 0, fps = 0, wall_s = 0;
  double latency_median_ms = 0, latency_p95_ms = 0;
  std::string error;
  std::vector<StageTiming> stages;
};

// Throws InputError naming the file when it is missing or not a JSON object.
RunStatsSummary read_run_stats(const std::filesystem::path& path);

}  // namespace yolotag::eval
