#pragma once
// The camera pose as OpenCV's PnP functions use it (rvec, tvec: camera_from_world), with the
// conversions and reprojection measures the solvers need.

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "yolotag/camera_model.hpp"

namespace yolotag::pnp {

struct CameraPose {
  cv::Vec3d rvec{0, 0, 0};
  cv::Vec3d tvec{0, 0, 0};

  Eigen::Isometry3d camera_from_world() const;
  static CameraPose from(const Eigen::Isometry3d& camera_from_world);
};

// Pixel residuals (projected - observed) with the camera's distortion, x and y interleaved.
std::vector<double> residuals(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                              const std::vector<cv::Point2d>& pixels, const CameraModel& camera);
// RMS of the corner distances, pixels.
double rms_error(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                 const std::vector<cv::Point2d>& pixels, const CameraModel& camera);
// True when every point lies in front of the camera.
bool all_in_front(const CameraPose& pose, const std::vector<cv::Point3d>& world);

// Roll, pitch, yaw of a rotation (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& r);
// Angle of the rotation between two orientations, radians.
double rotation_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace yolotag::pnp
