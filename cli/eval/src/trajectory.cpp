#include "yolotag_eval/trajectory.hpp"

#include <cmath>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

std::size_t Trajectory::valid_count() const {
  std::size_t n = 0;
  for (const auto& s : samples) n += s.valid ? 1 : 0;
  return n;
}

std::vector<Eigen::Vector3d> Trajectory::valid_positions() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(samples.size());
  for (const auto& s : samples)
    if (s.valid) out.push_back(s.position);
  return out;
}

double yaw_of(const Eigen::Quaterniond& q) {
  // Heading of the rotated body x axis: atan2 of R(1,0), R(0,0) (ZYX Euler yaw).
  const double siny = 2.0 * (q.w() * q.z() + q.x() * q.y());
  const double cosy = 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z());
  return std::atan2(siny, cosy);
}

double wrap_angle(double radians) {
  double a = std::fmod(radians + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  // fmod maps +pi to -pi; the documented range is (-pi, pi].
  a -= M_PI;
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

Trajectory make_trajectory(std::string name, const std::vector<double>& times,
                           const std::vector<Eigen::Vector3d>& positions,
                           const std::vector<double>& yaws) {
  if (!times.empty() && times.size() != positions.size())
    throw EvalError("make_trajectory(" + name + "): " + std::to_string(times.size()) +
                    " times for " + std::to_string(positions.size()) + " positions");
  if (!yaws.empty() && yaws.size() != positions.size())
    throw EvalError("make_trajectory(" + name + "): " + std::to_string(yaws.size()) +
                    " yaws for " + std::to_string(positions.size()) + " positions");
  Trajectory traj;
  traj.name = std::move(name);
  traj.has_time = !times.empty();
  traj.has_yaw = !yaws.empty();
  traj.samples.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    auto& s = traj.samples[i];
    s.position = positions[i];
    if (traj.has_time) s.t = times[i];
    if (traj.has_yaw) s.yaw = yaws[i];
  }
  return traj;
}

}  // namespace yolotag::eval
