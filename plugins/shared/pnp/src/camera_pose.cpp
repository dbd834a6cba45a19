#include "yolotag/pnp/camera_pose.hpp"

#include "yolotag/pnp/projection.hpp"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace yolotag::pnp {

Eigen::Isometry3d CameraPose::camera_from_world() const {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = r(i, j);
    out.translation()(i) = tvec[i];
  }
  return out;
}

CameraPose CameraPose::from(const Eigen::Isometry3d& camera_from_world) {
  cv::Matx33d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = camera_from_world.linear()(i, j);
  CameraPose p;
  cv::Rodrigues(r, p.rvec);
  for (int i = 0; i < 3; ++i) p.tvec[i] = camera_from_world.translation()(i);
  return p;
}

std::vector<double> residuals(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                              const std::vector<cv::Point2d>& pixels, const CameraModel& camera) {
  std::vector<cv::Point2d> projected;
  cv::projectPoints(world, pose.rvec, pose.tvec, cv::Mat(camera.K()), camera.distortion_mat(), projected);
  std::vector<double> r;
  r.reserve(2 * projected.size());
  for (std::size_t i = 0; i < projected.size(); ++i) {
    r.push_back(projected[i].x - pixels[i].x);
    r.push_back(projected[i].y - pixels[i].y);
  }
  return r;
}

double rms_error(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                 const std::vector<cv::Point2d>& pixels, const CameraModel& camera) {
  if (world.empty()) return 0.0;
  Eigen::VectorXd r;
  project_residuals(pose, world, pixels, camera, &r);
  return std::sqrt(r.squaredNorm() / static_cast<double>(world.size()));
}

bool all_in_front(const CameraPose& pose, const std::vector<cv::Point3d>& world) {
  const Eigen::Isometry3d cw = pose.camera_from_world();
  for (const auto& p : world) {
    if ((cw * Eigen::Vector3d(p.x, p.y, p.z)).z() <= 1e-6) return false;
  }
  return true;
}

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r) {
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  return {std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0))};
}

double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace yolotag::pnp
