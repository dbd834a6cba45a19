#pragma once
// A trajectory as the evaluation sees it: timed positions with an optional heading, and per
// sample whether the pipeline produced a pose at all (frames without one count against
// availability and are left out of every pose metric).

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace yolotag::eval {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct TrajectorySample {
  double t = kNaN;        // seconds; NaN when the file has no time column
  bool valid = true;      // false: the frame had no pose (position is meaningless)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // metres, world frame
  double yaw = kNaN;      // radians, heading of body x; NaN when unknown
  std::optional<Eigen::Quaterniond> orientation;       // world_from_body, when known
  std::size_t line = 0;   // 1-based line in the source file; 0 for samples made in memory
};

struct Trajectory {
  std::string name;               // file name or label, used in messages and plots
  bool has_time = false;          // every sample has a timestamp
  bool has_yaw = false;           // every valid sample has a yaw
  bool has_orientation = false;   // every valid sample has a quaternion
  bool has_valid_column = false;  // the file said per row whether a pose exists
  std::vector<TrajectorySample> samples;

  std::size_t size() const { return samples.size(); }
  std::size_t valid_count() const;
  // Positions of the valid samples, in order.
  std::vector<Eigen::Vector3d> valid_positions() const;
};

// Yaw (ZYX convention, heading of body x) of a rotation.
double yaw_of(const Eigen::Quaterniond& q);
// Wraps an angle to (-pi, pi].
double wrap_angle(double radians);

// A trajectory made in memory (tests, tools): every sample valid, times and yaws given.
// `yaws` may be empty (no yaw); otherwise it must have the size of `positions`.
Trajectory make_trajectory(std::string name, const std::vector<double>& times,
                           const std::vector<Eigen::Vector3d>& positions,
                           const std::vector<double>& yaws = {});

}  // namespace yolotag::eval
