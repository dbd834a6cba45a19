#include "flight.hpp"

#include <algorithm>
#include <cmath>

#include "random.hpp"

namespace yolotag::sim {

Vibration::Vibration(double rms_rad, double rms_m, std::uint64_t seed) : rms_rad_(rms_rad), rms_m_(rms_m) {
  SplitMix64 rng(seed ^ 0x5eedf11e5ULL);
  for (int axis = 0; axis < 6; ++axis)
    for (int k = 0; k < kTones; ++k) {
      // One tone per band so that the spectrum spreads between 6 and 40 Hz.
      const double lo = 6.0 * std::pow(40.0 / 6.0, k / double(kTones));
      const double hi = 6.0 * std::pow(40.0 / 6.0, (k + 1) / double(kTones));
      freq_[axis][k] = lo + (hi - lo) * rng.uniform();
      phase_[axis][k] = 2.0 * M_PI * rng.uniform();
    }
}

void Vibration::at(double t, Eigen::Vector3d* rotation, Eigen::Vector3d* translation) const {
  // RMS of a sum of kTones unit sinusoids is sqrt(kTones / 2).
  const double norm = 1.0 / std::sqrt(kTones / 2.0);
  for (int axis = 0; axis < 6; ++axis) {
    double s = 0.0;
    for (int k = 0; k < kTones; ++k) s += std::sin(2.0 * M_PI * freq_[axis][k] * t + phase_[axis][k]);
    s *= norm;
    if (axis < 3) (*rotation)[axis] = rms_rad_ * s;
    else (*translation)[axis - 3] = rms_m_ * s;
  }
}

Flight::Flight(std::unique_ptr<Path> path, FlightOptions options)
    : path_(std::move(path)),
      options_(options),
      vibration_(options.vibration_rad, options.vibration_m, options.seed) {}

double Flight::path_time(double t) const {
  const double lap = path_->lap_duration();
  if (path_->closed()) {
    const double w = std::fmod(t, lap);
    return w < 0.0 ? w + lap : w;
  }
  return std::clamp(t, 0.0, lap);
}

Eigen::Isometry3d Flight::nominal_world_from_body(double t) const {
  const double tp = path_time(t);
  const Eigen::Vector3d p = path_->derivative(tp, 0);
  const Eigen::Vector3d v = path_->derivative(tp, 1);
  const Eigen::Vector3d a = path_->derivative(tp, 2);

  double yaw = options_.yaw_rad;
  if (options_.yaw_mode == YawMode::kLookAt) {
    const Eigen::Vector3d d = options_.look_at - p;
    if (d.head<2>().norm() > 1e-6) yaw = std::atan2(d.y(), d.x());
  } else if (options_.yaw_mode == YawMode::kVelocity) {
    if (v.head<2>().norm() > 1e-3) yaw = std::atan2(v.y(), v.x());
  }

  Eigen::Matrix3d r;
  if (options_.tilt_from_acceleration) {
    // Thrust must point along a + g z: that fixes body z. Body x stays in the vertical plane
    // of the heading, so the ZYX yaw of the attitude (the framework's yaw) is exactly `yaw`.
    const Eigen::Vector3d z_b = (a + Eigen::Vector3d(0, 0, 9.81)).normalized();
    const Eigen::Vector3d y_c(-std::sin(yaw), std::cos(yaw), 0.0);
    const Eigen::Vector3d x_b = y_c.cross(z_b).normalized();
    r.col(0) = x_b;
    r.col(1) = z_b.cross(x_b);
    r.col(2) = z_b;
  } else {
    r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = p;
  return pose;
}

Eigen::Isometry3d Flight::world_from_body(double t) const {
  Eigen::Isometry3d pose = nominal_world_from_body(t);
  if (!vibration_.active()) return pose;
  Eigen::Vector3d rot, trans;
  vibration_.at(t, &rot, &trans);
  const double angle = rot.norm();
  if (angle > 0.0) pose.linear() = pose.linear() * Eigen::AngleAxisd(angle, rot / angle).toRotationMatrix();
  pose.translation() += trans;
  return pose;
}

}  // namespace yolotag::sim
