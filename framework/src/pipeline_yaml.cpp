// PipelineConfig::to_yaml: the resolved pipeline, in schema order, for --validate and diffs.
#include <yaml-cpp/yaml.h>

#include "yolotag/pipeline_config.hpp"

namespace yolotag {

namespace {

void emit_value(YAML::Emitter& out, const ParamValue& value) {
  struct Visitor {
    YAML::Emitter& out;
    void operator()(bool v) const { out << (v ? "true" : "false"); }
    void operator()(std::int64_t v) const { out << v; }
    void operator()(double v) const { out << format_value(ParamValue(v)); }
    void operator()(const std::string& v) const { out << YAML::DoubleQuoted << v; }
    void operator()(const std::vector<std::int64_t>& v) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (auto e : v) out << e;
      out << YAML::EndSeq;
    }
    void operator()(const std::vector<double>& v) const {
      out << YAML::Flow << YAML::BeginSeq;
      for (auto e : v) out << format_value(ParamValue(e));
      out << YAML::EndSeq;
    }
  };
  std::visit(Visitor{out}, value);
}

void emit_stage(YAML::Emitter& out, const StageConfig& stage) {
  out << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << stage.plugin;
  for (const auto& spec : stage.library->schema().specs()) {
    auto it = stage.params.values().find(spec.name);
    if (it == stage.params.values().end()) continue;  // optional and absent
    out << YAML::Key << spec.name << YAML::Value;
    emit_value(out, it->second);
  }
  out << YAML::EndMap;
}

void emit_vec3(YAML::Emitter& out, const Eigen::Vector3d& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < 3; ++i) out << format_value(ParamValue(v[i]));
  out << YAML::EndSeq;
}

}  // namespace

std::string PipelineConfig::to_yaml() const {
  YAML::Emitter out;
  out << YAML::BeginMap;
  if (!name.empty()) out << YAML::Key << "name" << YAML::Value << name;
  if (camera_calibration) {
    out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "calibration" << YAML::Value << YAML::DoubleQuoted << camera_calibration->string();
    out << YAML::Key << "mount" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "xyz" << YAML::Value;
    emit_vec3(out, camera_mount.xyz);
    out << YAML::Key << "rpy_deg" << YAML::Value;
    emit_vec3(out, camera_mount.rpy_deg);
    out << YAML::EndMap << YAML::EndMap;
  }
  if (map_path) out << YAML::Key << "map" << YAML::Value << YAML::DoubleQuoted << map_path->string();
  out << YAML::Key << "source" << YAML::Value;
  emit_stage(out, source);
  const std::pair<const char*, const std::optional<StageConfig>*> optional_stages[] = {
      {"detector", &detector}, {"solver", &solver}, {"filter", &filter}};
  for (const auto& [key, stage] : optional_stages) {
    if (!*stage) continue;
    out << YAML::Key << key << YAML::Value;
    emit_stage(out, **stage);
  }
  out << YAML::Key << "sinks" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : sinks) emit_stage(out, s);
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace yolotag
