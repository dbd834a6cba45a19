#pragma once
// The controller as the sink runs it, without the plugin wrapper: per frame, the pose estimate
// in, one vehicle command out. It estimates the velocity from successive poses, compensates the
// loop's latency (the pose is `latency` old when it arrives and the command acts `latency`
// later: the state and the reference are both taken `latency` ahead), runs the safety sequence
// (flight_sequence.hpp) and, where it flies, the control law (control_law.hpp).

#include <memory>
#include <optional>

#include <Eigen/Geometry>

#include "control_law.hpp"
#include "flight_sequence.hpp"
#include "time_warp.hpp"
#include "yolotag/trajectory/reference.hpp"
#include "yolotag/vehicle/sim_commands.hpp"

namespace yolotag::control {

struct ControllerSettings {
  ControlGains gains;
  ControlLimits limits;
  SequenceSettings sequence;   // start is filled from the reference
  double latency_s = 0.0;      // latency compensation
  double velocity_filter_s = 0.05;  // time constant of the velocity estimate's low-pass
  // The tilt reaches its command about one attitude time constant late (the Bebop2's attitude
  // loop, ~0.12 s in the model): the acceleration feed-forward is taken that much further ahead.
  double attitude_lead_s = 0.12;
  double laps = 1.0;    // closed references: laps to fly; open ones run once
  double ramp_s = 2.0;  // ease in and out of the reference (time_warp.hpp)
  double smoothing_s = 0.8;  // moving average of the reference (smoothed_reference.hpp); 0: none
};

struct ControllerOutput {
  vehicle::VehicleCommand command;
  SequenceStep step;
  trajectory::ReferenceSample reference;  // what the vehicle is asked to be at, at this frame's time
};

class Controller {
 public:
  // The reference is followed through a moving average of smoothing_s (ref_* shows the raw one).
  Controller(ControllerSettings settings, std::unique_ptr<trajectory::Reference> reference);
  // t: the frame's time (s); pose: the estimate of this frame, when valid.
  // link_restored: see FlightSequence::step.
  ControllerOutput on_frame(double t, const std::optional<Eigen::Isometry3d>& pose, bool link_restored = false);
  void abort(double t, const std::string& why) { sequence_.abort(t, why); }
  const FlightSequence& sequence() const { return sequence_; }
  trajectory::ReferenceSample start() const;

 private:
  ControllerSettings s_;
  const trajectory::Reference* raw_ = nullptr;         // the reference as given (owned by reference_)
  std::unique_ptr<trajectory::Reference> reference_;  // the smoothed one the law follows
  TimeWarp warp_;
  FlightSequence sequence_;
  ControlLaw law_;
  std::optional<double> last_t_;       // previous frame (for dt)
  std::optional<double> last_pose_t_;  // previous valid pose
  Eigen::Vector3d last_position_ = Eigen::Vector3d::Zero();
  double last_yaw_ = 0.0;
  VehicleEstimate estimate_;
  vehicle::PilotInput last_input_;
};

}  // namespace yolotag::control
