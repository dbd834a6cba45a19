#pragma once
// Small geometry helpers shared by every stage. Conventions (REP-103): world frame z up,
// body frame x forward, y left, z up; yaw is the heading of body x in the world x-y plane.

#include <Eigen/Geometry>

namespace yolotag {

// The 4-D view of a pose that the paper and most controllers use.
struct PoseXyzYaw {
  double x = 0, y = 0, z = 0;
  double yaw = 0;  // radians, (-pi, pi]
};

// Yaw of a rotation (ZYX Euler convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
double yaw_of(const Eigen::Matrix3d& rotation);

PoseXyzYaw to_xyz_yaw(const Eigen::Isometry3d& world_from_body);

// Replaces x, y, z and yaw of a pose, keeping its roll and pitch.
Eigen::Isometry3d with_xyz_yaw(const Eigen::Isometry3d& world_from_body, const PoseXyzYaw& v);

// Rotation from roll, pitch, yaw in radians (R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

// Wraps an angle to (-pi, pi].
double wrap_angle(double radians);

// Rotation from the camera's optical frame (x right, y down, z forward) to a REP-103
// camera_link frame (x forward, y left, z up).
Eigen::Matrix3d link_from_optical();

}  // namespace yolotag
