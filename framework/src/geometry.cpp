#include "yolotag/geometry.hpp"

#include <cmath>

namespace yolotag {

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double yaw_of(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

PoseXyzYaw to_xyz_yaw(const Eigen::Isometry3d& p) {
  const Eigen::Vector3d t = p.translation();
  return {t.x(), t.y(), t.z(), yaw_of(p.rotation())};
}

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d with_xyz_yaw(const Eigen::Isometry3d& p, const PoseXyzYaw& v) {
  // Remove the current yaw, keep roll and pitch, apply the new yaw.
  const Eigen::Matrix3d r = p.rotation();
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-yaw_of(r), Eigen::Vector3d::UnitZ()) * r;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(v.yaw, Eigen::Vector3d::UnitZ()) * tilt;
  out.translation() = Eigen::Vector3d(v.x, v.y, v.z);
  return out;
}

Eigen::Matrix3d link_from_optical() {
  // Columns: optical x (right) = link -y, optical y (down) = link -z, optical z = link x.
  Eigen::Matrix3d m;
  m << 0, 0, 1,
      -1, 0, 0,
       0, -1, 0;
  return m;
}

}  // namespace yolotag
