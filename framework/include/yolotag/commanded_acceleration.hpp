#pragma once
// The acceleration a controller sink's command implies, for a filter that uses it as a known
// input of its motion model (the `kalman` filter's control_input: commanded_acceleration).
//
// Flow: the controller publishes one value per frame it handles, under the frame's run index
// (FrameResult::index), on the FeedbackChannel named kCommandedAccelerationChannelName; the
// filter, before it filters frame n, takes the value of frame n - K, K >= 1 being the frames
// from a command's computation to its effect on the vehicle (video + command latency). With
// K >= 1 the value of frame n - K never depends on frame n, so an offline run waits for it
// (wait_for) and stays deterministic; a live run only looks (never waits). Configure order
// (sinks first) lets the filter find the channel at configure time.

#include <string>

#include <Eigen/Core>

#include "yolotag/feedback_channel.hpp"

namespace yolotag {

struct CommandedAcceleration {
  // The thrust's acceleration in the lab map's world frame (z up), m/s^2, as the sent command
  // makes it once the vehicle's attitude has followed it; without the drag (below).
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  bool horizontal_valid = false;  // x and y are known (false: hover, landed, a sequence phase)
  bool vertical_valid = false;    // z is known
  // The vehicle's linear drag per unit mass, 1/s, on the valid axes: the net acceleration is
  // world - drag_per_s * v, v the vehicle's own velocity (the filter knows it better than the
  // controller did when it computed the command).
  double drag_per_s = 0.0;
};

class CommandedAccelerationChannel : public FeedbackChannel<CommandedAcceleration> {
 public:
  ~CommandedAccelerationChannel() override;  // out of line: one type_info for every library
};

inline const std::string kCommandedAccelerationChannelName = "control.commanded_acceleration";

}  // namespace yolotag
