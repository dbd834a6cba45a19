#include "run_stats_json.hpp"

#include <yaml-cpp/yaml.h>

#include <limits>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

namespace {

double num(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  if (!v || !v.IsScalar()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

std::string text(const YAML::Node& n, const char* key) {
  const YAML::Node v = n[key];
  return v && v.IsScalar() ? v.as<std::string>() : std::string();
}

StageTiming stage_of(const YAML::Node& n, const std::string& name) {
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
  YAML::Node root;
  try {
    root = YAML::LoadFile(path.string());
  } catch (const YAML::BadFile&) {
    throw InputError(path.string(), 0, "cannot open the statistics file");
  } catch (const YAML::Exception& e) {
    throw InputError(path.string(), static_cast<std::size_t>(e.mark.line + 1), "not valid JSON: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path.string(), 0, "the statistics file is not a JSON object");
  RunStatsSummary r;
  r.frames = num(root, "frames");
  r.fps = num(root, "fps");
  r.wall_s = num(root, "wall_s");
  r.latency_median_ms = num(root, "latency_median_ms");
  r.latency_p95_ms = num(root, "latency_p95_ms");
  r.error = text(root, "error");
  const YAML::Node stages = root["stages"];
  if (stages && stages.IsMap()) {
    for (const auto& kv : stages)
      if (kv.second.IsMap()) r.stages.push_back(stage_of(kv.second, kv.first.as<std::string>()));
  } else if (stages && stages.IsSequence()) {
    for (const auto& s : stages)
      if (s.IsMap()) r.stages.push_back(stage_of(s, ""));
  }
  return r;
}

}  // namespace yolotag::eval
