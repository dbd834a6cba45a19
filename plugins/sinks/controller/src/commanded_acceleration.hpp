#pragma once
// The world-frame acceleration the sent piloting input implies, published for a filter that
// uses it as a known input (yolotag/commanded_acceleration.hpp).
//
// Horizontal: the tilt actually sent (after the control law's clamps and rate limits, as a
// fraction of the vehicle's max tilt) reaches the vehicle through its attitude loop, a
// first-order lag (the controller's attitude_lead_s models the same lag); thrust tilted by
// pitch p pushes along body x by g tan p, by roll r along body y by -g tan r (ARSDK signs:
// roll > 0 right, body y left); the estimated yaw turns it into the world frame. The value of
// a frame is the mean over the frame interval in which the command acts. The drag is left to
// the filter (drag_per_s), which knows the velocity at that time better.
// Vertical: not given. Gaz commands a vertical speed, and the acceleration it makes depends on
// the vehicle's vertical-speed loop gain, which the controller does not know (the sim's is
// 4 /s, a real Bebop2's unpublished), and on the vertical velocity, which the controller
// knows only from differenced poses.
// Hover, take-off, landing (no roll/pitch applied): not given; the vehicle's own velocity
// hold then flies it.

#include "yolotag/commanded_acceleration.hpp"
#include "yolotag/vehicle/quadrotor.hpp"

namespace yolotag::control {

class CommandedAccelerationModel {
 public:
  CommandedAccelerationModel(double max_tilt_deg, double gravity, double drag_per_s, double attitude_tau_s);
  // input: the command sent at this frame; yaw: the vehicle's estimated yaw (world, rad);
  // dt: seconds since the previous frame's command.
  CommandedAcceleration on_command(const vehicle::PilotInput& input, double yaw, double dt);

 private:
  double max_tilt_rad_, gravity_, drag_per_s_, tau_s_;
  double roll_ = 0.0, pitch_ = 0.0;  // the attitude the model expects, rad
};

}  // namespace yolotag::control
