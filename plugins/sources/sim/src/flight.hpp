#pragma once
// A flight: a path plus the body's attitude (yaw behaviour, the tilt a quadrotor needs to
// accelerate) plus body vibration. Gives the true world-from-body pose at any time.

#include <cstdint>
#include <memory>

#include <Eigen/Geometry>

#include "paths.hpp"

namespace yolotag::sim {

enum class YawMode { kFixed, kLookAt, kVelocity };

struct FlightOptions {
  YawMode yaw_mode = YawMode::kFixed;
  double yaw_rad = M_PI / 2;               // kFixed; also kVelocity's fallback when hovering
  Eigen::Vector3d look_at{2.84, 6.0, 0.724};  // kLookAt
  // Roll and pitch from the acceleration (differential flatness: thrust along a + g z).
  bool tilt_from_acceleration = true;
  double vibration_rad = 0.0;  // RMS of each rotation axis
  double vibration_m = 0.0;    // RMS of each translation axis
  std::uint64_t seed = 0;
};

// Small rigid motion of the body from propellers and frame: per axis a sum of sinusoids at
// seeded frequencies between 6 and 40 Hz. Smooth in time, so motion blur integrates it.
class Vibration {
 public:
  Vibration(double rms_rad, double rms_m, std::uint64_t seed);
  // Rotation vector (rad) and translation (m) offsets at time t.
  void at(double t, Eigen::Vector3d* rotation, Eigen::Vector3d* translation) const;
  bool active() const { return rms_rad_ > 0.0 || rms_m_ > 0.0; }

 private:
  static constexpr int kTones = 4;
  double rms_rad_, rms_m_;
  double freq_[6][kTones];
  double phase_[6][kTones];
};

class Flight {
 public:
  Flight(std::unique_ptr<Path> path, FlightOptions options);
  const Path& path() const { return *path_; }
  double lap_duration() const { return path_->lap_duration(); }
  // The true body pose at time t (closed paths loop, open ones hold their end).
  Eigen::Isometry3d world_from_body(double t) const;
  // The same without vibration (the commanded pose).
  Eigen::Isometry3d nominal_world_from_body(double t) const;

 private:
  double path_time(double t) const;
  std::unique_ptr<Path> path_;
  FlightOptions options_;
  Vibration vibration_;
};

}  // namespace yolotag::sim
