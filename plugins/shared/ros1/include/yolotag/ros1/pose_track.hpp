#pragma once
// A time-ordered series of poses (ground truth from motion capture, odometry) that can be
// asked for the pose at any instant inside it: position interpolated linearly, rotation by
// slerp. Motion capture runs at 100-200 Hz and cameras at 30 Hz with unrelated clocks, so
// a frame's stamp almost never equals a sample's.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

namespace yolotag::ros1 {

class PoseTrack {
 public:
  // Samples may come in any order; equal stamps keep the later sample.
  void add(double t, const Eigen::Isometry3d& pose);

  // The pose at `t`, or nullopt when `t` lies outside the samples or between two samples
  // more than `max_gap` seconds apart (a tracking dropout: interpolating across it would
  // invent a trajectory).
  std::optional<Eigen::Isometry3d> at(double t, double max_gap) const;

  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  double first_t() const { return samples_.front().t; }
  double last_t() const { return samples_.back().t; }

 private:
  struct Sample {
    double t;
    Eigen::Vector3d position;
    Eigen::Quaterniond rotation;
  };
  std::vector<Sample> samples_;
};

}  // namespace yolotag::ros1
