#include "yolotag/pnp/projection.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace yolotag::pnp {

void project_residuals(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                       const std::vector<cv::Point2d>& pixels, const CameraModel& camera, Eigen::VectorXd* r) {
  const Eigen::Vector3d rv(pose.rvec[0], pose.rvec[1], pose.rvec[2]);
  const double angle = rv.norm();
  const Eigen::Matrix3d rot =
      angle > 0 ? Eigen::AngleAxisd(angle, rv / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d t(pose.tvec[0], pose.tvec[1], pose.tvec[2]);
  const auto& d = camera.distortion();
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy(), skew = camera.K()(0, 1);
  r->resize(static_cast<Eigen::Index>(2 * world.size()));
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Eigen::Vector3d pc = rot * Eigen::Vector3d(world[i].x, world[i].y, world[i].z) + t;
    if (pc.z() <= 1e-9) {
      (*r)(static_cast<Eigen::Index>(2 * i)) = 1e6;
      (*r)(static_cast<Eigen::Index>(2 * i + 1)) = 1e6;
      continue;
    }
    const double x = pc.x() / pc.z(), y = pc.y() / pc.z();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    (*r)(static_cast<Eigen::Index>(2 * i)) = fx * xd + skew * yd + cx - pixels[i].x;
    (*r)(static_cast<Eigen::Index>(2 * i + 1)) = fy * yd + cy - pixels[i].y;
  }
}

}  // namespace yolotag::pnp
