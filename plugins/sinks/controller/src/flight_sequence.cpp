#include "flight_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace yolotag::control {

using vehicle::VehicleAction;

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kDisarmed: return "disarmed";
    case Phase::kTakingOff: return "taking_off";
    case Phase::kSettling: return "settling";
    case Phase::kFlying: return "flying";
    case Phase::kHover: return "hover";
    case Phase::kLanding: return "landing";
    case Phase::kLanded: return "landed";
  }
  return "?";
}

FlightSequence::FlightSequence(SequenceSettings settings, double fly_duration)
    : s_(settings), fly_duration_(fly_duration) {}

bool FlightSequence::airborne() const {
  return phase_ == Phase::kTakingOff || phase_ == Phase::kSettling || phase_ == Phase::kFlying ||
         phase_ == Phase::kHover;
}

bool FlightSequence::inside_fence(const Eigen::Vector3d& p) const {
  return (p.array() >= s_.fence_min.array()).all() && (p.array() <= s_.fence_max.array()).all();
}

void FlightSequence::go(Phase p, double t, std::string why) {
  phase_ = p;
  phase_start_ = t;
  event_ = std::move(why);
}

void FlightSequence::abort(double t, const std::string& why) {
  if (airborne()) go(Phase::kLanding, t, why);
}

SequenceStep FlightSequence::step(double t, const std::optional<Eigen::Vector3d>& pose, bool link_restored) {
  const Phase before = phase_;
  if (!started_) {
    started_ = true;
    last_pose_t_ = last_step_t_ = t;
    if (s_.arm) go(Phase::kTakingOff, t, "armed: take-off");
    else go(Phase::kDisarmed, t, "not armed (arm: false): hover only");
  }
  // The link was down since the previous frame (frames come over it, so none came): with no
  // PCMD the vehicle hovered where it was (its own failsafe, docs/control.md), so the
  // reference waits for the outage, as for a pose timeout, instead of having run on without the
  // vehicle. A gap in the frames with the link up is not this: the link kept sending the last
  // input, and the vehicle kept flying it.
  std::string gap_event;
  const double gap = t - last_step_t_;
  last_step_t_ = t;
  if (link_restored && (phase_ == Phase::kSettling || phase_ == Phase::kFlying)) {
    resume_ = phase_;
    hover_start_ = t - gap;
    gap_event = "link lost for " + std::to_string(std::lround(gap * 1000)) + " ms: hovered";
    const double kept = phase_start_;
    go(Phase::kHover, t, gap_event);
    phase_start_ = kept;
  }
  if (pose) last_pose_t_ = t;
  const double no_pose = t - last_pose_t_;

  // Failsafes, in order of severity.
  if (airborne() && pose && !inside_fence(*pose)) {
    std::ostringstream why;
    why << "geofence: estimate (" << pose->x() << ", " << pose->y() << ", " << pose->z() << ") outside ["
        << s_.fence_min.transpose() << "] .. [" << s_.fence_max.transpose() << "]: land";
    go(Phase::kLanding, t, why.str());
  }
  if ((phase_ == Phase::kSettling || phase_ == Phase::kFlying) && no_pose > s_.pose_timeout_s) {
    resume_ = phase_;
    hover_start_ = t;
    go(Phase::kHover, t, "no valid pose for " + std::to_string(static_cast<int>(no_pose * 1000)) + " ms: hover");
  }
  if (phase_ == Phase::kHover) {
    if (no_pose > s_.land_timeout_s) {
      go(Phase::kLanding, t, "no valid pose for " + std::to_string(static_cast<int>(no_pose * 1000)) + " ms: land");
    } else if (pose) {
      if (resume_ == Phase::kFlying) fly_start_ += t - hover_start_;  // the reference waited
      const double kept = phase_start_;
      go(resume_, t, std::string("pose back: ") + to_string(resume_));
      if (resume_ == Phase::kSettling) phase_start_ = kept;  // the settle timeout keeps counting
      if (!gap_event.empty()) event_ = gap_event + "; " + event_;  // both in this frame's log row
    }
  }

  // The sequence proper.
  switch (phase_) {
    case Phase::kTakingOff:
      if (t - phase_start_ >= s_.takeoff_s) {
        go(Phase::kSettling, t, "take-off done: settle at the reference's start");
        settled_since_ = -1.0;
        last_pose_t_ = t;  // the pose timeout counts from here (on the ground the camera may see nothing)
      }
      break;
    case Phase::kSettling:
      if (pose && (*pose - s_.start).norm() <= s_.settle_tolerance_m) {
        if (settled_since_ < 0) settled_since_ = t;
        if (t - settled_since_ >= s_.settle_hold_s) {
          go(Phase::kFlying, t, "settled at the start: fly");
          fly_start_ = t;
          break;
        }
      } else if (pose) {
        settled_since_ = -1.0;
      }
      if (t - phase_start_ > s_.settle_timeout_s) go(Phase::kLanding, t, "settle timeout: land");
      break;
    case Phase::kFlying:
      if (t - fly_start_ >= fly_duration_) go(Phase::kLanding, t, "reference done: land");
      break;
    case Phase::kLanding:
      if (t - phase_start_ >= s_.landing_s) go(Phase::kLanded, t, "landed");
      break;
    default: break;
  }

  SequenceStep out;
  out.phase = phase_;
  out.transition = phase_ != before || !gap_event.empty();  // an outage hovered and resumed in one frame
  switch (phase_) {
    case Phase::kTakingOff: out.action = VehicleAction::kTakeOff; break;
    case Phase::kLanding:
    case Phase::kLanded: out.action = VehicleAction::kLand; break;
    default: out.action = VehicleAction::kNone;
  }
  const bool steering = phase_ == Phase::kSettling || phase_ == Phase::kFlying;
  out.control = steering && pose.has_value();
  out.hold = steering && !pose.has_value();
  out.following = phase_ == Phase::kFlying || (phase_ == Phase::kHover && resume_ == Phase::kFlying);
  out.reference_time = phase_ == Phase::kFlying ? t - fly_start_ : phase_ == Phase::kHover ? hover_start_ - fly_start_ : 0.0;
  return out;
}

}  // namespace yolotag::control
