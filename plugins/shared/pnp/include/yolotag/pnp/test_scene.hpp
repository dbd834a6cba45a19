#pragma once
// The lab of the paper for the solver tests: the Bebop2 camera, the eight-marker wall and the
// pipelines' camera mounting, plus helpers that project markers to detections.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "yolotag/camera_model.hpp"
#include "yolotag/detection.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/testkit.hpp"

namespace scene {

inline std::shared_ptr<const yolotag::CameraModel> camera() {
  static auto c = std::make_shared<const yolotag::CameraModel>(yolotag::CameraModel::load_yaml(
      std::string(YOLOTAG_SOURCE_DIR) + "/pipelines/config/bebop2_camera.yaml"));
  return c;
}
inline std::shared_ptr<const yolotag::LandmarkMap> wall() {
  static auto m = std::make_shared<const yolotag::LandmarkMap>(yolotag::LandmarkMap::load_yaml(
      std::string(YOLOTAG_SOURCE_DIR) + "/pipelines/config/lab_wall_map.yaml"));
  return m;
}
inline Eigen::Isometry3d mount() {
  yolotag::CameraMount m;
  m.xyz = Eigen::Vector3d(0.09, 0, 0);
  return m.body_from_camera();
}

// A body pose in the room facing the wall (yaw 90 deg = body x along world +y).
inline Eigen::Isometry3d body(double x, double y, double z, double yaw_deg, double roll_deg = 0,
                              double pitch_deg = 0) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = yolotag::rotation_from_rpy(roll_deg * M_PI / 180, pitch_deg * M_PI / 180, yaw_deg * M_PI / 180);
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

// Detections of every marker of `map` fully inside the image, corners with Gaussian noise.
inline std::vector<yolotag::Detection> project(const yolotag::LandmarkMap& map, const yolotag::CameraModel& cam,
                                               const Eigen::Isometry3d& world_from_body,
                                               const Eigen::Isometry3d& body_from_camera, double noise_px,
                                               std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, noise_px);
  const Eigen::Isometry3d camera_from_world = (world_from_body * body_from_camera).inverse();
  std::vector<yolotag::Detection> out;
  for (const auto& lm : map.landmarks()) {
    yolotag::Detection d;
    d.id = lm.id;
    d.confidence = 1.0;
    d.detector = "synthetic";
    bool inside = true;
    const auto corners = lm.world_corners();
    for (int i = 0; i < 4; ++i) {
      cv::Point2d px;
      if (!cam.project(camera_from_world * corners[i], &px)) inside = false;
      if (px.x < 0 || px.y < 0 || px.x > cam.width() - 1 || px.y > cam.height() - 1) inside = false;
      // Two statements: the order of a call's arguments is unspecified (GCC draws y first,
      // clang x), and the noise must be the same whichever compiler built the test.
      const double dx = noise(rng);
      const double dy = noise(rng);
      d.corners[i] = px + cv::Point2d(dx, dy);
    }
    if (inside) out.push_back(d);
  }
  return out;
}

inline yolotag::testkit::HarnessOptions options(const Eigen::Isometry3d& body_from_camera = mount(),
                                                std::shared_ptr<const yolotag::LandmarkMap> map = wall()) {
  yolotag::testkit::HarnessOptions o;
  o.camera = camera();
  o.map = std::move(map);
  o.body_from_camera = body_from_camera;
  return o;
}

inline double position_error(const yolotag::PoseEstimate& p, const Eigen::Isometry3d& truth) {
  return (p.world_from_body.translation() - truth.translation()).norm();
}
inline double rotation_error_deg(const yolotag::PoseEstimate& p, const Eigen::Isometry3d& truth) {
  return Eigen::AngleAxisd(p.world_from_body.linear().transpose() * truth.linear()).angle() * 180 / M_PI;
}

}  // namespace scene
