#include "yolotag/run_stats.hpp"

#include <cstdio>
#include <sstream>

namespace yolotag {

namespace {
std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

std::string RunStats::to_json() const {
  std::ostringstream o;
  o << "{\"frames\": " << frames << ", \"fps\": " << num(fps) << ", \"wall_s\": " << num(wall_s)
    << ", \"dropped\": " << dropped << ", \"detections\": " << detections
    << ", \"valid_poses\": " << valid_poses << ", \"latency_median_ms\": " << num(latency_median_ms)
    << ", \"latency_p95_ms\": " << num(latency_p95_ms)
    << ", \"cpu_s\": " << num(cpu_s) << ", \"cpu_ms_per_frame\": " << num(cpu_ms_per_frame)
    << ", \"interrupted\": " << (interrupted ? "true" : "false") << ", \"error\": \""
    << json_escape(error) << "\", \"stages\": {";
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const auto& s = stages[i];
    o << (i ? ", " : "") << "\"" << json_escape(s.stage) << "\": {\"plugin\": \"" << json_escape(s.plugin)
      << "\", \"items\": " << s.items << ", \"dropped\": " << s.dropped << ", \"median_ms\": "
      << num(s.median_ms) << ", \"p95_ms\": " << num(s.p95_ms) << ", \"mean_ms\": " << num(s.mean_ms)
      << ", \"max_ms\": " << num(s.max_ms) << ", \"cpu_s\": " << num(s.cpu_s)
      << ", \"cpu_ms_per_item\": " << num(s.cpu_ms_per_item) << "}";
  }
  o << "}}\n";
  return o.str();
}

std::string RunStats::to_table() const {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-14s %8s %8s %10s %10s %10s %12s\n", "stage", "plugin", "items",
                "dropped", "median ms", "p95 ms", "mean ms", "CPU ms/item");
  o << line;
  double stage_cpu_s = 0;
  for (const auto& s : stages) {
    std::snprintf(line, sizeof line, "%-12s %-14s %8llu %8llu %10.3f %10.3f %10.3f %12.3f\n", s.stage.c_str(),
                  s.plugin.c_str(), static_cast<unsigned long long>(s.items),
                  static_cast<unsigned long long>(s.dropped), s.median_ms, s.p95_ms, s.mean_ms, s.cpu_ms_per_item);
    o << line;
    stage_cpu_s += s.cpu_s;
  }
  std::snprintf(line, sizeof line,
                "%llu frames in %.2f s: %.1f FPS; %llu dropped; %llu detections; %llu valid poses; "
                "latency median %.2f ms, p95 %.2f ms%s\n",
                static_cast<unsigned long long>(frames), wall_s, fps,
                static_cast<unsigned long long>(dropped), static_cast<unsigned long long>(detections),
                static_cast<unsigned long long>(valid_poses), latency_median_ms, latency_p95_ms,
                interrupted ? " (interrupted)" : "");
  o << line;
  std::snprintf(line, sizeof line, "CPU %.2f s (all threads): %.2f ms per frame\n", cpu_s, cpu_ms_per_frame);
  o << line;
  if (frames > 0) {
    // The stages' own threads, and the rest: libraries' worker threads, queues, the runtime.
    std::snprintf(line, sizeof line, "CPU per frame: %.2f ms in the stages' threads, %.2f ms in other threads\n",
                  1000.0 * stage_cpu_s / frames, 1000.0 * (cpu_s - stage_cpu_s) / frames);
    o << line;
  }
  return o.str();
}

}  // namespace yolotag
