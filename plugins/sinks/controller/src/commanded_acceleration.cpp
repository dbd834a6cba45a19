#include "commanded_acceleration.hpp"

#include <algorithm>
#include <cmath>

namespace yolotag::control {

CommandedAccelerationModel::CommandedAccelerationModel(double max_tilt_deg, double gravity, double drag_per_s,
                                                       double attitude_tau_s)
    : max_tilt_rad_(max_tilt_deg * M_PI / 180.0), gravity_(gravity), drag_per_s_(drag_per_s),
      tau_s_(attitude_tau_s) {}

CommandedAcceleration CommandedAccelerationModel::on_command(const vehicle::PilotInput& input, double yaw,
                                                            double dt) {
  CommandedAcceleration out;
  if (!input.flag) {
    // The vehicle's velocity hold flies it: the attitude it will take is not ours to know.
    roll_ = pitch_ = 0.0;
    return out;
  }
  const double roll_cmd = std::clamp(input.roll, -1.0, 1.0) * max_tilt_rad_;
  const double pitch_cmd = std::clamp(input.pitch, -1.0, 1.0) * max_tilt_rad_;
  // Mean attitude over the interval the command acts: the first-order response's start plus
  // (1 - mean of exp(-s / tau)) of the step.
  const double h = std::max(dt, 0.0);
  const double mean_gain = (tau_s_ > 0.0 && h > 0.0) ? 1.0 - tau_s_ / h * (1.0 - std::exp(-h / tau_s_)) : 1.0;
  const double end_gain = (tau_s_ > 0.0) ? 1.0 - std::exp(-h / tau_s_) : 1.0;
  const double roll = roll_ + mean_gain * (roll_cmd - roll_);
  const double pitch = pitch_ + mean_gain * (pitch_cmd - pitch_);
  roll_ += end_gain * (roll_cmd - roll_);
  pitch_ += end_gain * (pitch_cmd - pitch_);
  const double ax = gravity_ * std::tan(pitch), ay = -gravity_ * std::tan(roll);  // body frame
  const double c = std::cos(yaw), s = std::sin(yaw);
  out.world = Eigen::Vector3d(c * ax - s * ay, s * ax + c * ay, 0.0);
  out.horizontal_valid = true;
  out.drag_per_s = drag_per_s_;
  return out;
}

}  // namespace yolotag::control
