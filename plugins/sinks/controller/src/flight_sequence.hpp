#pragma once
// The controller's safety sequence, one step per frame (frame time t, seconds):
//
//   disarmed ──(arm)──▶ taking_off ──takeoff_s──▶ settling ──at the start for settle_hold_s──▶ flying
//        flying ──fly_duration done──▶ landing ──landing_s──▶ landed
//   settling / flying ──no valid pose for pose_timeout──▶ hover ──pose back──▶ (the phase it left)
//   hover ──no valid pose for land_timeout──▶ landing
//   taking_off / settling / flying / hover ──estimate outside the geofence──▶ landing
//   settling ──settle_timeout──▶ landing
//
// Disarmed, the controller sends nothing but hover (PCMD flag 0); it never takes off. The
// reference time stops while the vehicle hovers without a pose and goes on where it stopped.
// Each transition records why it happened (event()).

#include <optional>
#include <string>

#include <Eigen/Core>

#include "yolotag/vehicle/sim_commands.hpp"

namespace yolotag::control {

enum class Phase { kDisarmed, kTakingOff, kSettling, kFlying, kHover, kLanding, kLanded };
const char* to_string(Phase p);

struct SequenceSettings {
  bool arm = false;
  double takeoff_s = 4.0;           // a Bebop2 climbs to ~1 m in ~3 s
  double settle_tolerance_m = 0.05;
  double settle_hold_s = 1.0;
  double settle_timeout_s = 20.0;
  double pose_timeout_s = 0.3;
  double land_timeout_s = 2.0;
  double landing_s = 4.0;           // after the land command: landed
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // the reference's start: settle there
  Eigen::Vector3d fence_min = Eigen::Vector3d::Zero(), fence_max = Eigen::Vector3d::Zero();  // already shrunk by the margin
};

struct SequenceStep {
  Phase phase = Phase::kDisarmed;
  vehicle::VehicleAction action = vehicle::VehicleAction::kNone;
  bool control = false;              // fly by the control law
  bool hold = false;                 // no pose this frame (within pose_timeout): repeat the last input
                                     // (neither: hover input, flag 0)
  double reference_time = 0.0;       // where on the reference (control only)
  bool following = false;            // on the reference: flying, or hovering out of flying
  bool transition = false;           // the phase changed at this step, or a gap hovered and resumed (event() says why)
};

class FlightSequence {
 public:
  // fly_duration: how long the fly phase lasts (reference time, without hover pauses).
  FlightSequence(SequenceSettings settings, double fly_duration);
  // pose: the estimated position when this frame has a valid pose.
  // link_restored: the vehicle's link was lost and is back since the previous frame (a live
  // source's Frame::link_losses went up): the vehicle hovered meanwhile, so the reference waits.
  SequenceStep step(double t, const std::optional<Eigen::Vector3d>& pose, bool link_restored = false);
  Phase phase() const { return phase_; }
  const std::string& event() const { return event_; }
  bool finished() const { return phase_ == Phase::kLanded; }
  bool airborne() const;
  // The run is ending (end of input, an error): land if airborne.
  void abort(double t, const std::string& why);

 private:
  void go(Phase p, double t, std::string why);
  bool inside_fence(const Eigen::Vector3d& p) const;
  SequenceSettings s_;
  double fly_duration_;
  Phase phase_ = Phase::kDisarmed;
  Phase resume_ = Phase::kSettling;   // the phase hover returns to
  bool started_ = false;
  double phase_start_ = 0.0;
  double last_pose_t_ = 0.0;
  double last_step_t_ = 0.0;         // the previous frame's time (where a link outage began)
  double settled_since_ = -1.0;
  double fly_start_ = 0.0;            // reference time = t - fly_start_
  double hover_start_ = 0.0;
  std::string event_;
};

}  // namespace yolotag::control
