#pragma once
// What the runtime hands every stage at configure(): the static world (camera, landmark map,
// camera mounting), shared read-only by all stages and loaded once, and the run's shared
// objects (a vehicle link, a feedback channel; see shared_objects.hpp).

#include <filesystem>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/shared_objects.hpp"

namespace yolotag {

struct StageContext {
  std::string stage;  // "source", "detector", "sinks.1", ...; prefixes the stage's messages
  std::shared_ptr<const CameraModel> camera;  // null unless the pipeline has `camera:`
  std::shared_ptr<const LandmarkMap> map;     // null unless the pipeline has `map:`
  // Pose of the camera's optical frame (x right, y down, z forward) in the body frame.
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
  std::filesystem::path pipeline_dir;  // folder of the pipeline file
  // The run's named shared objects; valid from configure() until the stage is destroyed.
  // Never null when the runtime, make_stage() or the test kit configures a stage.
  SharedObjects* shared = nullptr;

  // Warnings go to stderr prefixed with the stage; they never stop a run.
  void warn(const std::string& message) const;
};

}  // namespace yolotag
