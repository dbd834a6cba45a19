#pragma once
// Counters and timings of one run, printed at the end and written by --stats-json.

#include <cstdint>
#include <string>
#include <vector>

namespace yolotag {

struct StageStats {
  std::string stage;   // "source", "detector", "sinks.0", ...
  std::string plugin;
  std::uint64_t items = 0;    // items the stage handled
  std::uint64_t dropped = 0;  // live sources: frames replaced before downstream took them
  double median_ms = 0, p95_ms = 0, mean_ms = 0, max_ms = 0;  // time inside the stage call
  // CPU time of the stage's own thread inside its calls (CLOCK_THREAD_CPUTIME_ID), in total and
  // per item. Worker threads a library starts (OpenCV's, libapriltag's) are not in it: they
  // count only in RunStats::cpu_s, whose remainder over the stages' sum is theirs and the
  // runtime's.
  double cpu_s = 0, cpu_ms_per_item = 0;
};

struct RunStats {
  std::uint64_t frames = 0;        // frames that reached the sinks
  std::uint64_t dropped = 0;       // frames dropped (live sources)
  std::uint64_t detections = 0;
  std::uint64_t valid_poses = 0;   // after the filter
  double wall_s = 0, fps = 0;      // fps = frames / wall_s
  // Frame::received (when the source set it: a live frame's last byte) or else the source's
  // output -> every sink's write() done.
  double latency_median_ms = 0, latency_p95_ms = 0;
  // CPU time (user + system) of the whole process, every thread (libraries' worker threads
  // too), from the start of the run to its end (configure and close excluded); per frame that
  // reached the sinks.
  double cpu_s = 0, cpu_ms_per_frame = 0;
  bool interrupted = false;        // SIGINT/SIGTERM or stop request
  std::string error;               // non-empty: a stage failed (exit code 1)
  std::vector<StageStats> stages;

  std::string to_json() const;
  std::string to_table() const;  // human-readable summary
};

}  // namespace yolotag
