#include "yolotag/pipeline_config.hpp"

#include "yolotag/make_stage.hpp"

#include <algorithm>
#include <map>

#include "yolotag/geometry.hpp"
#include "yolotag/output_paths.hpp"
#include "yaml_util.hpp"

namespace yolotag {

namespace fs = std::filesystem;

Override Override::parse(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError({ConfigIssue{"--set " + text, "", "expected key.path=value"}});
  return Override{text.substr(0, eq), text.substr(eq + 1)};
}

Eigen::Isometry3d CameraMount::body_from_camera() const {
  const double d2r = M_PI / 180.0;
  Eigen::Isometry3d body_from_link = Eigen::Isometry3d::Identity();
  body_from_link.linear() = rotation_from_rpy(rpy_deg.x() * d2r, rpy_deg.y() * d2r, rpy_deg.z() * d2r);
  body_from_link.translation() = xyz;
  Eigen::Isometry3d link_from_opt = Eigen::Isometry3d::Identity();
  link_from_opt.linear() = link_from_optical();
  return body_from_link * link_from_opt;
}

std::vector<const StageConfig*> PipelineConfig::stages() const {
  std::vector<const StageConfig*> out{&source};
  if (detector) out.push_back(&*detector);
  if (solver) out.push_back(&*solver);
  if (filter) out.push_back(&*filter);
  for (const auto& s : sinks) out.push_back(&s);
  return out;
}

namespace {

const std::vector<std::string> kTopLevelKeys{"name", "camera", "map", "source", "detector",
                                             "solver", "filter", "sinks"};

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key_path) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

// Why an input file named in the pipeline cannot be read, or "" when it exists. The throwing
// fs::exists would escape the validator as a filesystem_error on a name the system refuses
// (a component over NAME_MAX: ENAMETOOLONG, a symlink loop: ELOOP).
std::string missing_input_reason(const fs::path& path) {
  std::error_code ec;
  if (fs::exists(path, ec)) return "";
  if (ec) return "cannot be opened: " + path.string() + " (" + ec.message() + ")";
  return "no such file: " + path.string();
}

// A list index as --set writes it. Nine digits at most: no list is that long, and the check must
// not overflow std::stoul on "sinks.99999999999999999999".
bool is_index(const std::string& s) {
  return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

class Validator {
 public:
  Validator(std::string display_name, fs::path base_dir, const PluginRegistry& registry)
      : file_(std::move(display_name)), base_dir_(std::move(base_dir)), registry_(registry) {}

  void apply_overrides(YAML::Node root, const std::vector<Override>& overrides) {
    for (const auto& o : overrides) {
      const std::string origin = "--set " + o.key_path + "=" + o.value;
      YAML::Node value;
      try {
        value = YAML::Load(o.value);
      } catch (const YAML::Exception& e) {
        issues_.push_back({origin, o.key_path, "value is not valid YAML: " + e.msg});
        continue;
      }
      if (!value) value = YAML::Node(o.value);
      std::vector<std::string> parts = split_path(o.key_path);
      if (std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); })) {
        issues_.push_back({origin, o.key_path, "empty segment in key path"});
        continue;
      }
      YAML::Node cur;
      cur.reset(root);
      std::string walked;
      bool ok = true;
      for (std::size_t i = 0; i < parts.size() && ok; ++i) {
        const std::string& part = parts[i];
        const bool last = i + 1 == parts.size();
        walked += (walked.empty() ? "" : ".") + part;
        if (cur.IsSequence()) {
          if (!is_index(part) || std::stoul(part) > cur.size()) {
            issues_.push_back({origin, walked, "'" + part + "' is not an index of a list of " +
                                                   std::to_string(cur.size()) + " (use 0.." +
                                                   std::to_string(cur.size()) + ", the last to append)"});
            ok = false;
            break;
          }
          const std::size_t idx = std::stoul(part);
          if (idx == cur.size()) cur.push_back(last ? value : YAML::Node(YAML::NodeType::Map));
          else if (last) cur[idx] = value;
          if (!last) {
            YAML::Node next = cur[idx];
            cur.reset(next);
          }
        } else if (cur.IsMap() || cur.IsNull()) {
          if (last) {
            cur[part] = value;
          } else {
            if (!cur[part]) cur[part] = YAML::Node(YAML::NodeType::Map);
            YAML::Node next = cur[part];
            cur.reset(next);
          }
        } else {
          issues_.push_back({origin, walked, "cannot set a key inside the scalar '" + cur.Scalar() + "'"});
          ok = false;
        }
      }
      if (ok) overridden_[o.key_path] = origin;
    }
  }

  // Where to point a message about `node` at `key_path`: the --set that set it, or the file.
  std::string where(const YAML::Node& node, const std::string& key_path) const {
    for (const auto& [path, origin] : overridden_)
      if (key_path == path || key_path.rfind(path + ".", 0) == 0) return origin;
    return detail::location(file_, node);
  }
  // Relative paths: against the pipeline's folder, or the working directory for --set values.
  fs::path resolve(const std::string& value, const std::string& key_path) const {
    fs::path p(value);
    if (p.is_absolute()) return p.lexically_normal();
    const bool from_command_line = overridden_.count(key_path) != 0;
    return ((from_command_line ? fs::current_path() : base_dir_) / p).lexically_normal();
  }

  void issue(const YAML::Node& node, const std::string& key_path, std::string message) {
    issues_.push_back({where(node, key_path), key_path, std::move(message)});
  }

  std::optional<StageConfig> stage(const YAML::Node& node, PluginKind kind, const std::string& key_path) {
    if (!node.IsMap()) {
      issue(node, key_path, std::string("expected a mapping with 'plugin:' naming a ") + to_string(kind));
      return std::nullopt;
    }
    const YAML::Node plugin_node = node["plugin"];
    if (!plugin_node || !plugin_node.IsScalar() || plugin_node.Scalar().empty()) {
      issue(plugin_node ? plugin_node : node, key_path + ".plugin",
            std::string("missing 'plugin:' (the ") + to_string(kind) + " to use; available: " +
                join(registry_.names(kind)) + ")");
      return std::nullopt;
    }
    StageConfig out;
    out.key_path = key_path;
    out.plugin = plugin_node.Scalar();
    try {
      out.library = registry_.get(kind, out.plugin);
    } catch (const Error& e) {
      issue(plugin_node, key_path + ".plugin",
            e.what() + detail::suggestion_suffix(out.plugin, registry_.names(kind)));
      return std::nullopt;
    }
    const ParamSchema& schema = out.library->schema();
    std::vector<std::string> known;
    for (const auto& s : schema.specs()) known.push_back(s.name);

    std::map<std::string, ParamValue> values;
    bool ok = true;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key == "plugin") continue;
      const std::string path = key_path + "." + key;
      const ParamSpec* spec = schema.find(key);
      if (spec == nullptr) {
        issue(it->first, path, "unknown key '" + key + "' for plugin '" + out.plugin + "'" +
                                   detail::suggestion_suffix(key, known));
        ok = false;
        continue;
      }
      std::string error;
      auto value = detail::parse_value(it->second, spec->type, &error);
      if (!value) {
        issue(it->second, path, error + " (" + spec->rule_text() + ")");
        ok = false;
        continue;
      }
      if (std::string broken = spec->check(*value); !broken.empty()) {
        issue(it->second, path, broken);
        ok = false;
        continue;
      }
      if (spec->type == ParamType::kPath) {
        const fs::path resolved = resolve(std::get<std::string>(*value), path);
        std::error_code ec;
        if (spec->must_exist && !fs::exists(resolved, ec)) {
          issue(it->second, path, "no such file or directory: " + resolved.string());
          ok = false;
          continue;
        }
        value = ParamValue(resolved.string());
      }
      values[key] = *value;
    }
    for (const auto& spec : schema.specs()) {
      if (values.count(spec.name) || node[spec.name]) continue;
      if (spec.default_value) {
        values[spec.name] = *spec.default_value;
      } else if (spec.required) {
        issue(node, key_path + "." + spec.name,
              "missing required key '" + spec.name + "' for plugin '" + out.plugin + "' (" +
                  spec.rule_text() + (spec.doc.empty() ? "" : ": " + spec.doc) + ")");
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    out.params = Params(std::move(values));
    return out;
  }

  void camera(const YAML::Node& node, PipelineConfig* config) {
    if (node.IsScalar()) {
      issue(node, "camera", "expected a mapping: camera: {calibration: FILE, mount: {xyz: [..], rpy_deg: [..]}}");
      return;
    }
    if (!node.IsMap()) {
      issue(node, "camera", "expected a mapping with 'calibration:'");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key != "calibration" && key != "mount")
        issue(it->first, "camera." + key,
              "unknown key '" + key + "'" + detail::suggestion_suffix(key, {"calibration", "mount"}));
    }
    const YAML::Node cal = node["calibration"];
    if (!cal || !cal.IsScalar()) {
      issue(cal ? cal : node, "camera.calibration", "missing 'calibration:' (a ROS camera_info YAML file)");
    } else {
      const fs::path path = resolve(cal.Scalar(), "camera.calibration");
      config->camera_calibration = path;
      if (const std::string why = missing_input_reason(path); !why.empty()) {
        issue(cal, "camera.calibration", why);
      } else {
        try {
          config->camera = std::make_shared<CameraModel>(CameraModel::load_yaml(path));
        } catch (const ConfigError& e) {
          for (const auto& i : e.issues()) issues_.push_back(i);
        }
      }
    }
    if (const YAML::Node mount = node["mount"]) {
      if (!mount.IsMap()) {
        issue(mount, "camera.mount", "expected {xyz: [x, y, z], rpy_deg: [roll, pitch, yaw]}");
        return;
      }
      for (auto it = mount.begin(); it != mount.end(); ++it) {
        const std::string key = it->first.Scalar();
        const std::string path = "camera.mount." + key;
        if (key != "xyz" && key != "rpy_deg") {
          issue(it->first, path, "unknown key '" + key + "'" + detail::suggestion_suffix(key, {"xyz", "rpy_deg"}));
          continue;
        }
        std::string error;
        auto value = detail::parse_value(it->second, ParamType::kDoubleList, &error);
        if (!value || std::get<std::vector<double>>(*value).size() != 3) {
          issue(it->second, path, value ? "expected 3 numbers" : error);
          continue;
        }
        const auto& v = std::get<std::vector<double>>(*value);
        (key == "xyz" ? config->camera_mount.xyz : config->camera_mount.rpy_deg) = Eigen::Vector3d(v[0], v[1], v[2]);
      }
    }
  }

  void map(const YAML::Node& node, PipelineConfig* config) {
    if (!node.IsScalar()) {
      issue(node, "map", "expected the path of a landmark map YAML file");
      return;
    }
    const fs::path path = resolve(node.Scalar(), "map");
    config->map_path = path;
    if (const std::string why = missing_input_reason(path); !why.empty()) {
      issue(node, "map", why);
      return;
    }
    try {
      config->map = std::make_shared<LandmarkMap>(LandmarkMap::load_yaml(path));
    } catch (const ConfigError& e) {
      for (const auto& i : e.issues()) issues_.push_back(i);
    }
  }

  PipelineConfig pipeline(const YAML::Node& root) {
    PipelineConfig config;
    if (!root.IsMap()) {
      issues_.push_back({file_, "", "a pipeline file must be a mapping with source: and sinks:"});
      throw ConfigError(issues_);
    }
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(kTopLevelKeys.begin(), kTopLevelKeys.end(), key) == kTopLevelKeys.end())
        issue(it->first, key, "unknown top-level key '" + key + "'" + detail::suggestion_suffix(key, kTopLevelKeys));
    }
    if (root["name"]) config.name = root["name"].Scalar();
    if (root["camera"]) camera(root["camera"], &config);
    if (root["map"]) map(root["map"], &config);

    if (!root["source"]) {
      issues_.push_back({file_, "source", "missing required key 'source' (available sources: " +
                                              join(registry_.names(PluginKind::kSource)) + ")"});
    } else if (auto s = stage(root["source"], PluginKind::kSource, "source")) {
      config.source = std::move(*s);
    }
    const std::pair<const char*, PluginKind> optional_stages[] = {
        {"detector", PluginKind::kDetector}, {"solver", PluginKind::kSolver}, {"filter", PluginKind::kFilter}};
    for (const auto& [key, kind] : optional_stages) {
      const YAML::Node n = root[key];
      if (!n || n.IsNull()) continue;
      auto s = stage(n, kind, key);
      if (!s) continue;
      if (kind == PluginKind::kDetector) config.detector = std::move(s);
      if (kind == PluginKind::kSolver) config.solver = std::move(s);
      if (kind == PluginKind::kFilter) config.filter = std::move(s);
    }
    const YAML::Node sinks = root["sinks"];
    if (!sinks) {
      issues_.push_back({file_, "sinks", "missing required key 'sinks' (a list; available sinks: " +
                                             join(registry_.names(PluginKind::kSink)) + ")"});
    } else if (!sinks.IsSequence() || sinks.size() == 0) {
      issue(sinks, "sinks", "expected a non-empty list of sinks, e.g. [{plugin: csv, path: out.csv}]");
    } else {
      for (std::size_t i = 0; i < sinks.size(); ++i)
        if (auto s = stage(sinks[i], PluginKind::kSink, "sinks." + std::to_string(i)))
          config.sinks.push_back(std::move(*s));
    }
    // The order of the chain and what each stage needs from the static world. `detector: null`
    // is no detector: a solver after it would run and never give a pose.
    auto present = [&](const char* key) { return root[key] && !root[key].IsNull(); };
    if (present("solver") && !present("detector"))
      issue(root["solver"], "solver", "a solver needs a detector: add 'detector:'");
    if (present("filter") && !present("solver"))
      issue(root["filter"], "filter", "a filter smooths poses: it needs a 'solver:'");
    check_family(root, config);
    config.file = pipeline_file_;
    check_outputs(root, config);
    // A source that may bring its own calibration defers the camera check to make_stage(),
    // once it is configured and knows.
    const bool source_may_bring_camera = config.source.library && (config.source.library->needs() & kMayProvideCamera);
    for (const StageConfig* s : config.stages()) {
      if (!s->library) continue;
      const bool camera_known = root["camera"] || (source_may_bring_camera && s != &config.source);
      const std::string unmet = unmet_need(s->library->needs(), s->plugin, camera_known, bool(root["map"]));
      if (!unmet.empty()) issue(node_at(root, s->key_path), s->key_path, unmet);
    }
    if (!issues_.empty()) throw ConfigError(issues_);
    return config;
  }

  const std::vector<ConfigIssue>& issues() const { return issues_; }
  void set_pipeline_file(fs::path file) { pipeline_file_ = std::move(file); }

 private:
  // A detector that decodes one tag family (a `family` parameter) finds none of the markers of
  // a map of another family; a detector whose `decode` switch is off reads ids from elsewhere.
  void check_family(const YAML::Node& root, const PipelineConfig& config) {
    if (!config.map || !config.detector || !config.detector->params.has("family")) return;
    const Params& p = config.detector->params;
    if (p.has("decode") && !p.get_bool("decode")) return;
    const std::string family = p.get_string("family");
    if (family == config.map->family()) return;
    const YAML::Node at = root["detector"]["family"] ? root["detector"]["family"] : root["detector"];
    issue(at, "detector.family",
          "'" + family + "', but the map (" + config.map_path->string() + ") is of family '" + config.map->family() +
              "': the detector would find none of its markers (set family: " + config.map->family() +
              (root["detector"]["family"] ? "" : "; " + family + " is the default") + ")");
  }

  // No output over an input or over another output (output_paths.cpp).
  void check_outputs(const YAML::Node& root, const PipelineConfig& config) {
    const std::vector<NamedPath> inputs = input_paths(config), outputs = output_paths(config);
    for (const NamedPath& out : outputs) {
      const std::string why = output_collision(out, inputs, outputs);
      if (why.empty()) continue;
      const std::string stage = out.key_path.substr(0, out.key_path.rfind('.'));
      const YAML::Node stage_node = node_at(root, stage);
      const YAML::Node value = stage_node[out.key_path.substr(stage.size() + 1)];
      issue(value ? value : stage_node, out.key_path, why);
    }
  }

  static std::string join(const std::vector<std::string>& v) {
    if (v.empty()) return "none";
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  }
  static YAML::Node node_at(const YAML::Node& root, const std::string& key_path) {
    if (key_path.rfind("sinks.", 0) == 0) return root["sinks"][std::stoul(key_path.substr(6))];
    return root[key_path];
  }

  std::string file_;
  fs::path base_dir_;
  fs::path pipeline_file_;  // absolute; empty for text
  const PluginRegistry& registry_;
  std::map<std::string, std::string> overridden_;
  std::vector<ConfigIssue> issues_;
};

PipelineConfig finish(Validator& v, YAML::Node root, const std::vector<Override>& overrides) {
  v.apply_overrides(root, overrides);
  return v.pipeline(root);
}

}  // namespace

PipelineConfig load_pipeline(const fs::path& file, const std::vector<Override>& overrides,
                             const PluginRegistry& registry) {
  YAML::Node root = detail::load_yaml_file(file);
  const fs::path absolute = fs::absolute(file).lexically_normal();
  Validator v(file.string(), absolute.parent_path(), registry);
  v.set_pipeline_file(absolute);
  return finish(v, root, overrides);
}

PipelineConfig load_pipeline_text(const std::string& yaml, const std::string& display_name,
                                  const fs::path& base_dir, const std::vector<Override>& overrides,
                                  const PluginRegistry& registry) {
  YAML::Node root = detail::load_yaml_text(yaml, display_name);
  Validator v(display_name, base_dir, registry);
  return finish(v, root, overrides);
}

StageConfig load_stage_text(const std::string& yaml, PluginKind kind, const fs::path& base_dir,
                            const PluginRegistry& registry) {
  YAML::Node node = detail::load_yaml_text(yaml, "<stage>");
  Validator v("<stage>", base_dir, registry);
  auto stage = v.stage(node, kind, to_string(kind));
  if (!stage) throw ConfigError(v.issues());
  return std::move(*stage);
}

}  // namespace yolotag
