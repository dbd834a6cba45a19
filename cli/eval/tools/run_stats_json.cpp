#include "run_stats_json.hpp"

#include <limits>

#include "yolotag/common/csv.hpp"
#include "yolotag/common/json.hpp"
#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

namespace {

using common::Json;

double num(const Json& n, const char* key) {
  const auto it = n.find(key);
  if (it == n.end() || !it->is_number()) return std::numeric_limits<double>::quiet_NaN();
  return it->get<double>();
}

std::string text(const Json& n, const char* key) {
  const auto it = n.find(key);
  return it != n.end() && it->is_string() ? it->get<std::string>() : std::string();
}

StageTiming stage_of(const Json& n, const std::string& name) {
  StageTiming s;
  s.stage = name.empty() ? text(n, "stage") : name;
  s.plugin = text(n, "plugin");
  s.items = num(n, "items");
  s.median_ms = num(n, "median_ms");
  s.p95_ms = num(n, "p95_ms");
  s.mean_ms = num(n, "mean_ms");
  s.max_ms = num(n, "max_ms");
  return s;
}

}  // namespace

RunStatsSummary read_run_stats(const std::filesystem::path& path) {
  const std::string text_of_file = common::read_text_file(path.string());  // InputError when missing
  Json root;
  try {
    root = Json::parse(text_of_file);
  } catch (const Json::parse_error& e) {
    throw InputError(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) throw InputError(path.string(), 0, "the statistics file is not a JSON object");
  RunStatsSummary r;
  r.frames = num(root, "frames");
  r.fps = num(root, "fps");
  r.wall_s = num(root, "wall_s");
  r.latency_median_ms = num(root, "latency_median_ms");
  r.latency_p95_ms = num(root, "latency_p95_ms");
  r.error = text(root, "error");
  const auto stages = root.find("stages");
  if (stages != root.end() && stages->is_object()) {
    for (const auto& [name, stage] : stages->items())
      if (stage.is_object()) r.stages.push_back(stage_of(stage, name));
  } else if (stages != root.end() && stages->is_array()) {
    for (const auto& s : *stages)
      if (s.is_object()) r.stages.push_back(stage_of(s, ""));
  }
  return r;
}

}  // namespace yolotag::eval
