#pragma once
// Covariance of the body pose (x, y, z, roll, pitch, yaw) from the Jacobian of the pixel
// residuals (central differences through the camera model): Cov(camera pose) = s^2 (J^T J)^-1 with s^2 the residual variance per coordinate
// (RSS / (2N - 6)), floored at pixel_sigma^2 so that a lucky fit of four corners is not taken
// for certainty; then propagated to the body pose through the numeric Jacobian of the map
// (rvec, tvec) -> (x, y, z, roll, pitch, yaw) of world_from_body.

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "yolotag/pnp/camera_pose.hpp"
#include "yolotag/pnp/correspondences.hpp"

namespace yolotag::pnp {

std::optional<Eigen::Matrix<double, 6, 6>> body_covariance(const CameraPose& pose, const PointSet& points,
                                                           const CameraModel& camera,
                                                           const Eigen::Isometry3d& body_from_camera,
                                                           double pixel_sigma);

// world_from_body of a camera pose.
Eigen::Isometry3d body_pose(const CameraPose& pose, const Eigen::Isometry3d& body_from_camera);

}  // namespace yolotag::pnp
