#pragma once
// A pipeline file, parsed and validated whole before any stage is created.
//
//   name: optional text
//   camera: {calibration: FILE, mount: {xyz: [x, y, z], rpy_deg: [r, p, y]}}
//   map: FILE
//   source:   {plugin: NAME, ...parameters}
//   detector: {plugin: NAME, ...}        optional
//   solver:   {plugin: NAME, ...}        optional, needs a detector
//   filter:   {plugin: NAME, ...}        optional, needs a solver
//   sinks:    [{plugin: NAME, ...}, ...] at least one
//
// Relative paths in the file resolve against the file's folder; paths given with --set
// resolve against the working directory.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/params.hpp"
#include "yolotag/plugin_library.hpp"
#include "yolotag/plugin_registry.hpp"

namespace yolotag {

// `--set key.path=value`; the value is YAML ("[1, 2]", "true", "text").
struct Override {
  std::string key_path;
  std::string value;
  static Override parse(const std::string& text);  // throws ConfigError on "no '='"
};

struct StageConfig {
  std::string key_path;  // "source", "detector", "sinks.0", ...
  std::string plugin;
  std::shared_ptr<const PluginLibrary> library;
  Params params;
};

// The camera mounting: pose of the camera in the body frame. `xyz` is the camera's position;
// `rpy_deg` rotates a REP-103 camera_link (x along the optical axis, y left, z up) relative to
// the body. Zero rotation means a camera looking straight ahead along body x.
struct CameraMount {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();
  Eigen::Isometry3d body_from_camera() const;  // to the optical frame
};

struct PipelineConfig {
  std::filesystem::path file;  // absolute; empty for in-memory text
  std::string name;
  std::optional<std::filesystem::path> camera_calibration;
  CameraMount camera_mount;
  std::optional<std::filesystem::path> map_path;
  std::shared_ptr<const CameraModel> camera;  // loaded when camera: is given
  std::shared_ptr<const LandmarkMap> map;     // loaded when map: is given

  StageConfig source;
  std::optional<StageConfig> detector, solver, filter;
  std::vector<StageConfig> sinks;

  // The resolved pipeline (defaults filled, paths absolute) as YAML, in a stable order, so
  // that two configurations can be diffed.
  std::string to_yaml() const;
  // Every configured stage, in pipeline order.
  std::vector<const StageConfig*> stages() const;
};

// Throws ConfigError with every issue found (exit code 2). Plugin lookups go through
// `registry`.
PipelineConfig load_pipeline(const std::filesystem::path& file,
                             const std::vector<Override>& overrides,
                             const PluginRegistry& registry);
// Same, for YAML text (tests, tools). `display_name` stands in for the file name in messages.
PipelineConfig load_pipeline_text(const std::string& yaml, const std::string& display_name,
                                  const std::filesystem::path& base_dir,
                                  const std::vector<Override>& overrides,
                                  const PluginRegistry& registry);

// Validates one stage mapping ({plugin: NAME, ...}) of the given kind on its own: the
// test kit's entry point.
StageConfig load_stage_text(const std::string& yaml, PluginKind kind,
                            const std::filesystem::path& base_dir,
                            const PluginRegistry& registry);

}  // namespace yolotag
