#include "yolotag/ros1/pose_track.hpp"

#include <algorithm>

namespace yolotag::ros1 {

void PoseTrack::add(double t, const Eigen::Isometry3d& pose) {
  Sample s{t, pose.translation(), Eigen::Quaterniond(pose.rotation()).normalized()};
  // Bags are nearly time-ordered, so this is an append almost always.
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t,
                             [](double v, const Sample& x) { return v < x.t; });
  if (it != samples_.begin() && std::prev(it)->t == t) {
    *std::prev(it) = s;
  } else {
    samples_.insert(it, s);
  }
}

std::optional<Eigen::Isometry3d> PoseTrack::at(double t, double max_gap) const {
  if (samples_.empty() || t < samples_.front().t || t > samples_.back().t) return std::nullopt;
  auto hi = std::lower_bound(samples_.begin(), samples_.end(), t,
                             [](const Sample& x, double v) { return x.t < v; });
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (hi->t == t) {
    out.linear() = hi->rotation.toRotationMatrix();
    out.translation() = hi->position;
    return out;
  }
  const Sample& b = *hi;
  const Sample& a = *std::prev(hi);
  if (b.t - a.t > max_gap) return std::nullopt;
  const double alpha = (t - a.t) / (b.t - a.t);
  out.translation() = (1.0 - alpha) * a.position + alpha * b.position;
  out.linear() = a.rotation.slerp(alpha, b.rotation).normalized().toRotationMatrix();
  return out;
}

}  // namespace yolotag::ros1
