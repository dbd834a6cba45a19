#include "controller.hpp"

#include <cmath>

#include "smoothed_reference.hpp"

namespace yolotag::control {
namespace {

double yaw_of(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  return std::atan2(r(1, 0), r(0, 0));  // ZYX yaw: heading of body x
}

ControllerSettings with_start(ControllerSettings s, const trajectory::Reference& ref) {
  s.sequence.start = ref.at(0.0).position;
  return s;
}

}  // namespace

Controller::Controller(ControllerSettings settings, std::unique_ptr<trajectory::Reference> reference)
    : s_(with_start(settings, *reference)),
      raw_(reference.get()),
      reference_(std::make_unique<SmoothedReference>(std::move(reference), settings.smoothing_s)),
      warp_(reference_->closed() ? s_.laps * reference_->duration() : reference_->duration(), s_.ramp_s),
      sequence_(s_.sequence, warp_.fly_duration()),
      law_(s_.gains, s_.limits) {}

trajectory::ReferenceSample Controller::start() const {
  trajectory::ReferenceSample hold = raw_->at(0.0);
  hold.velocity.setZero();
  hold.acceleration.setZero();
  hold.yaw_rate = 0.0;
  return hold;
}

ControllerOutput Controller::on_frame(double t, const std::optional<Eigen::Isometry3d>& pose, bool link_restored) {
  const double dt = last_t_ ? std::max(t - *last_t_, 0.0) : 0.0;
  last_t_ = t;
  std::optional<Eigen::Vector3d> position;
  if (pose) {
    position = pose->translation();
    const double yaw = yaw_of(*pose);
    if (last_pose_t_ && t - *last_pose_t_ > 1e-6 && t - *last_pose_t_ < 0.5) {
      const double h = t - *last_pose_t_;
      const double a = h / (s_.velocity_filter_s + h);
      estimate_.velocity += a * ((*position - last_position_) / h - estimate_.velocity);
      estimate_.yaw_rate += a * (wrap_angle(yaw - last_yaw_) / h - estimate_.yaw_rate);
    } else {
      estimate_.velocity.setZero();  // first pose, or after a long gap: no rate known
      estimate_.yaw_rate = 0.0;
    }
    last_pose_t_ = t;
    last_position_ = *position;
    last_yaw_ = yaw;
    // Where the vehicle will be when this frame's command acts.
    estimate_.position = *position + estimate_.velocity * s_.latency_s;
    estimate_.yaw = wrap_angle(yaw + estimate_.yaw_rate * s_.latency_s);
  }

  ControllerOutput out;
  out.step = sequence_.step(t, position, link_restored);
  out.command.action = out.step.action;
  if (out.step.following) {
    out.reference = warp_.at(*raw_, out.step.reference_time);
  } else {
    out.reference = start();
  }
  if (out.step.control) {
    trajectory::ReferenceSample ahead = start();
    if (out.step.phase == Phase::kFlying) {
      ahead = warp_.at(*reference_, out.step.reference_time + s_.latency_s);
      ahead.acceleration = warp_.at(*reference_, out.step.reference_time + s_.latency_s + s_.attitude_lead_s).acceleration;
    }
    out.command.input = law_.update(ahead, estimate_, dt);
  } else if (out.step.hold) {
    out.command.input = last_input_;
  } else {
    out.command.input = vehicle::PilotInput{};  // hover
    if (out.step.phase != Phase::kHover) law_.reset();
    else law_.hovered();
  }
  last_input_ = out.command.input;
  out.command.finished = sequence_.finished();
  return out;
}

}  // namespace yolotag::control
