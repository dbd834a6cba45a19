#include "yolotag/pnp/covariance.hpp"

#include "yolotag/pnp/projection.hpp"

#include <cmath>

#include <Eigen/Dense>

#include "yolotag/geometry.hpp"

namespace yolotag::pnp {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

Vector6 body_state(const CameraPose& p, const Eigen::Isometry3d& body_from_camera) {
  const Eigen::Isometry3d wb = body_pose(p, body_from_camera);
  Vector6 q;
  q.head<3>() = wb.translation();
  q.tail<3>() = rpy_of(wb.linear());
  return q;
}

}  // namespace

Eigen::Isometry3d body_pose(const CameraPose& pose, const Eigen::Isometry3d& body_from_camera) {
  return pose.camera_from_world().inverse() * body_from_camera.inverse();
}

std::optional<Eigen::Matrix<double, 6, 6>> body_covariance(const CameraPose& pose, const PointSet& points,
                                                           const CameraModel& camera,
                                                           const Eigen::Isometry3d& body_from_camera,
                                                           double pixel_sigma) {
  const std::size_t n = points.world.size();
  if (n < 3) return std::nullopt;
  // Jacobian of the residuals by central differences on the fast projection (as in the LM).
  Eigen::VectorXd r, plus, minus;
  project_residuals(pose, points.world, points.pixels, camera, &r);
  const double rss = r.squaredNorm();
  Eigen::MatrixXd j(static_cast<Eigen::Index>(2 * n), 6);
  for (int k = 0; k < 6; ++k) {
    CameraPose a = pose, b = pose;
    (k < 3 ? a.rvec[k] : a.tvec[k - 3]) += 1e-7;
    (k < 3 ? b.rvec[k] : b.tvec[k - 3]) -= 1e-7;
    project_residuals(a, points.world, points.pixels, camera, &plus);
    project_residuals(b, points.world, points.pixels, camera, &minus);
    j.col(k) = (plus - minus) / 2e-7;
  }
  const double dof = static_cast<double>(2 * n) - 6.0;
  const double s2 = std::max(dof > 0 ? rss / dof : 0.0, pixel_sigma * pixel_sigma);
  const Eigen::Matrix<double, 6, 6> info = j.transpose() * j;
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(info, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto sv = svd.singularValues();
  if (sv(5) <= 1e-12 * sv(0)) return std::nullopt;  // unobservable direction: no honest covariance
  const Eigen::Matrix<double, 6, 6> cov_camera = s2 * svd.solve(Eigen::Matrix<double, 6, 6>::Identity());

  // Numeric Jacobian of the body state with respect to (rvec, tvec), central differences.
  Eigen::Matrix<double, 6, 6> g;
  const double h = 1e-6;
  for (int k = 0; k < 6; ++k) {
    CameraPose plus = pose, minus = pose;
    if (k < 3) {
      plus.rvec[k] += h;
      minus.rvec[k] -= h;
    } else {
      plus.tvec[k - 3] += h;
      minus.tvec[k - 3] -= h;
    }
    Vector6 d = body_state(plus, body_from_camera) - body_state(minus, body_from_camera);
    for (int a = 3; a < 6; ++a) d(a) = wrap_angle(d(a));
    g.col(k) = d / (2 * h);
  }
  return g * cov_camera * g.transpose();
}

}  // namespace yolotag::pnp
