// The `kalman` filter stage: a constant-velocity or constant-acceleration Kalman filter on
// x, y, z and yaw of the body pose, causal (with gating, gap handling and latency
// compensation) or as an offline Rauch-Tung-Striebel smoother. Rules in README.md; the filter
// itself is src/kalman_core.* (shared with the tests and tools/kalman_tune).

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kalman_core.hpp"
#include "yolotag/commanded_acceleration.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/params.hpp"
#include "yolotag/plugin.hpp"

namespace yolotag::kalman {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kPoseIndex[kAxes] = {0, 1, 2, 5};  // x, y, z, yaw in the 6x6 (x y z roll pitch yaw)

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

class KalmanStage final : public Filter {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_enum("mode", {"causal", "smoother"}, "causal")
        .describe("causal: one output per input, no delay; smoother: Rauch-Tung-Striebel over the "
                  "whole run (offline), all output at flush()");
    s.add_enum("model", {"constant_velocity", "constant_acceleration"}, "constant_velocity")
        .describe("motion model of each axis (x, y, z, yaw)");
    s.add_double("process_xy", 0.5).range(1e-9, 1e6)
        .describe("sqrt of the PSD of the white acceleration (constant_velocity, m/s^1.5) or "
                  "jerk (constant_acceleration, m/s^2.5) driving x and y");
    s.add_double("process_z", 0.5).range(1e-9, 1e6).describe("the same for z");
    s.add_double("process_yaw_deg", 30.0).range(1e-9, 1e9).describe("the same for yaw, degrees");
    s.add_bool("use_pose_covariance", true)
        .describe("measurement noise from each pose's covariance when the solver gives one");
    s.add_double("covariance_scale", 1.0).range(1e-9, 1e9)
        .describe("multiplies the pose covariance (variances) before use");
    s.add_double("sigma_xy", 0.01).range(1e-9, 1e6)
        .describe("measurement std of x, y, m, for poses without a covariance");
    s.add_double("sigma_z", 0.03).range(1e-9, 1e6).describe("the same for z, m");
    s.add_double("sigma_yaw_deg", 0.5).range(1e-9, 1e6).describe("the same for yaw, degrees");
    s.add_double("gate_chi2", 0.0).range(0.0, 1e9)
        .describe("Mahalanobis gate on the innovation (chi-square, 4 dof; 18.47 = 0.1 % false "
                  "rejections, the value to use when poses come without a covariance); 0, the "
                  "default, disables it. A gated pose is output as the prediction, valid, "
                  "reason 'gated (...)'");
    s.add_int("max_gated", 3).range(1, 1000000)
        .describe("after this many consecutive gated poses the next one re-anchors the filter "
                  "(position from the pose, velocity kept)");
    s.add_double("max_gap_s", 0.5).range(1e-6, 1e6)
        .describe("a longer interval between poses restarts the filter on the next pose");
    s.add_double("init_velocity_sigma", 1.0).range(1e-9, 1e6)
        .describe("prior std of the velocity at a (re)start, m/s (yaw: rad/s)");
    s.add_double("predict_ms", 0.0).range(0.0, 10000.0)
        .describe("causal only: output the state extrapolated this far past the frame's time "
                  "(latency compensation); the timestamp stays the frame's");
    s.add_enum("control_input", {"none", "commanded_acceleration"}, "none")
        .describe("commanded_acceleration: the controller sink's commanded acceleration (closed loop) as a known "
                  "input of the constant-velocity model (p += v dt + u dt^2/2, v += u dt, with the vehicle's "
                  "drag); needs a controller sink, mode causal and model constant_velocity");
    s.add_int("control_delay_frames", 7).range(1, 100)
        .describe("the prediction to frame n uses the command computed at frame n - this: the sim's video (5) + "
                  "command (1) latency frames, + 1 because the interval before frame n is flown on the command "
                  "that acted at frame n - 1");
    s.add_bool("use_telemetry_velocity", false)
        .describe("update the velocity of x, y, z with the vehicle's telemetry velocity (Bebop2 navdata, NED of the "
                  "vehicle's yaw reference, turned into the map frame by the telemetry yaw and the pose's yaw), "
                  "once per report");
    s.add_double("telemetry_velocity_sigma", 0.1).range(1e-6, 100)
        .describe("std of the telemetry velocity, m/s per axis");
    s.add_double("telemetry_max_age_ms", 250.0).range(0.0, 10000.0)
        .describe("a telemetry report older than this at the frame's arrival (live sources) is not used");
    s.add_string("record_path", "")
        .describe("if set, writes every raw input (pose and 4x4 covariance) to this CSV, for "
                  "kalman_tune");
    return s;
  }

  void configure(const Params& params, const StageContext& context) override {
    stage_ = context.stage.empty() ? "filter" : context.stage;
    smoother_ = params.get_string("mode") == "smoother";
    Options o;
    o.model = params.get_string("model") == "constant_acceleration" ? Model::kConstantAcceleration
                                                                     : Model::kConstantVelocity;
    o.process_sigma = {params.get_double("process_xy"), params.get_double("process_xy"),
                       params.get_double("process_z"), params.get_double("process_yaw_deg") * kDeg};
    o.gate_chi2 = params.get_double("gate_chi2");
    o.max_consecutive_gated = static_cast<int>(params.get_int("max_gated"));
    o.max_gap_s = params.get_double("max_gap_s");
    o.init_velocity_sigma = params.get_double("init_velocity_sigma");
    noise_.use_pose_covariance = params.get_bool("use_pose_covariance");
    noise_.covariance_scale = params.get_double("covariance_scale");
    noise_.sigma = Vector4(params.get_double("sigma_xy"), params.get_double("sigma_xy"),
                           params.get_double("sigma_z"), params.get_double("sigma_yaw_deg") * kDeg);
    predict_s_ = params.get_double("predict_ms") / 1000.0;
    if (smoother_ && predict_s_ > 0.0) {
      throw ConfigError("predict_ms", "is " + text(predict_s_ * 1000.0) +
                                          "; latency compensation is for mode: causal (the "
                                          "smoother is offline), set it to 0");
    }
    if (o.gate_chi2 > 0.0 && o.gate_chi2 < 1.0) {
      throw ConfigError("gate_chi2", "is " + text(o.gate_chi2) + "; below 1 it would gate most "
                                     "good poses (the mean NIS is 4): use >= 1, or 0 to disable");
    }
    filter_ = std::make_unique<KalmanFilter>(o);
    configure_inputs(params, context, o);
    const std::string record = params.get_string("record_path");
    if (!record.empty()) {
      std::filesystem::path path(record);
      if (path.is_relative()) path = context.pipeline_dir / path;
      if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
      record_.open(path);
      if (!record_) throw ConfigError("record_path", "cannot write '" + path.string() + "'");
      record_ << record_header() << "\n";
    }
  }

  // Without the runtime's frame information (a direct caller): the run index is the count of
  // estimates pushed, as in a run (every frame passes the filter, in order); no telemetry.
  std::vector<PoseEstimate> push(const PoseEstimate& raw) override {
    return push_input(FilterInput{raw, pushed_, nullptr, false, std::nullopt});
  }

  std::vector<PoseEstimate> push_input(const FilterInput& input) override {
    const PoseEstimate& raw = input.raw;
    pushed_ = input.index + 1;
    if (channel_) add_input_segment(input);
    if (record_.is_open()) write_record(raw);
    if (smoother_) {
      held_.push_back(raw);
      return {};
    }
    if (!raw.valid) return {raw};  // a gap: passed on; the state waits, the next step predicts over it
    const Step& step = push_filter(raw, &input);
    if (predict_s_ > 0.0) {
      Eigen::VectorXd x;
      Eigen::MatrixXd p;
      filter_->extrapolate(predict_s_, &x, &p);
      return {output(raw, step, x, p)};
    }
    return {output(raw, step, step.x, step.p)};
  }

  std::vector<PoseEstimate> flush() override {
    if (!smoother_) return {};
    std::vector<PoseEstimate> out = std::move(held_);
    held_.clear();
    // Forward pass over the valid poses, split into segments at each (re)start; then the
    // backward pass per segment.
    std::vector<std::size_t> index;
    std::vector<Step> steps;
    auto smooth_segment = [&]() {
      std::vector<Eigen::VectorXd> xs;
      std::vector<Eigen::MatrixXd> ps;
      rts_smooth(steps, &xs, &ps);
      for (std::size_t k = 0; k < steps.size(); ++k) out[index[k]] = output(out[index[k]], steps[k], xs[k], ps[k]);
      steps.clear();
      index.clear();
    };
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!out[i].valid) continue;
      const Step& s = push_filter(out[i]);
      if (s.kind == StepKind::kStart && !steps.empty()) smooth_segment();
      steps.push_back(s);
      index.push_back(i);
    }
    smooth_segment();
    return out;
  }

  void close() override {
    if (record_.is_open()) record_.close();
  }

 private:
  void configure_inputs(const Params& params, const StageContext& context, const Options& o) {
    delay_ = static_cast<std::uint64_t>(params.get_int("control_delay_frames"));
    if (params.get_string("control_input") == "commanded_acceleration") {
      if (smoother_)
        throw ConfigError("control_input", "commanded_acceleration is for mode: causal (the smoother runs after "
                                           "the flight, the controller's feedback is for the live loop)");
      if (o.model != Model::kConstantVelocity)
        throw ConfigError("control_input", "commanded_acceleration needs model: constant_velocity (the "
                                           "constant-acceleration model estimates the acceleration itself: a known "
                                           "input would count it twice)");
      // Sinks are configured before the filter: the controller has created the channel by now.
      channel_ = context.shared ? context.shared->find<CommandedAccelerationChannel>(kCommandedAccelerationChannelName)
                                : nullptr;
      if (!channel_)
        throw ConfigError("control_input", "commanded_acceleration needs a controller sink in the pipeline's sinks "
                                           "(it publishes the acceleration of its commands); none is there");
    }
    use_velocity_ = params.get_bool("use_telemetry_velocity");
    if (use_velocity_ && smoother_)
      throw ConfigError("use_telemetry_velocity", "is for mode: causal");
    velocity_sigma_ = params.get_double("telemetry_velocity_sigma");
    velocity_max_age_s_ = params.get_double("telemetry_max_age_ms") / 1000.0;
  }

  // The input over the interval that ends at this frame: the command of frame index - delay
  // (docs/filters.md, "Optional inputs"). Offline runs wait for it (deterministic: that frame
  // has left the filter and the controller publishes every frame in order); live runs only look.
  void add_input_segment(const FilterInput& input) {
    const double t = input.raw.t;
    if (last_frame_t_ && input.index >= delay_) {
      InputSegment seg;
      seg.dt = std::max(t - *last_frame_t_, 0.0);
      std::optional<CommandedAcceleration> a;
      bool timed_out = false;
      if (input.live) {
        a = channel_->wait_for(input.index - delay_, std::chrono::milliseconds(0), &timed_out);
      } else {
        a = channel_->wait_for(input.index - delay_, std::chrono::milliseconds(30000), &timed_out);
        if (timed_out)
          throw StageError(stage_, "no commanded acceleration from the controller for frame " +
                                       std::to_string(input.index - delay_) + " within 30 s");
      }
      if (a) {
        seg.a = a->world;
        seg.xy = a->horizontal_valid;
        seg.z = a->vertical_valid;
        seg.drag_per_s = a->drag_per_s;
      }
      pending_.push_back(seg);
    } else if (last_frame_t_) {
      pending_.push_back({std::max(t - *last_frame_t_, 0.0), Eigen::Vector3d::Zero(), false, false, 0.0});
    }
    last_frame_t_ = t;
  }

  // The telemetry's velocity in the map's world frame, when this frame brings a report not used
  // yet and fresh enough. NED (x north, y east, z down, yaw clockwise from north) -> the z-up
  // frame (north, -east, up), whose heading is -yaw_ned; the map's yaw of the same body is
  // yaw_world, so world = Rz(yaw_world + yaw_ned) * (v_n, -v_e, -v_d).
  bool telemetry_velocity(const FilterInput& input, double yaw_world, Eigen::Vector3d* v) {
    if (!use_velocity_ || !input.telemetry) return false;
    const VehicleTelemetry& tm = *input.telemetry;
    if (!tm.velocity_ned || !tm.yaw) return false;
    // `received` is the newest of any report (attitude and speed come at 5 Hz each): a report
    // counts as new only when the speed itself changed too, so one report is used once.
    if (used_velocity_ && tm.received == used_received_) return false;
    if (used_velocity_ && *tm.velocity_ned == used_ned_) return false;
    if (input.received && std::chrono::duration<double>(*input.received - tm.received).count() > velocity_max_age_s_)
      return false;
    const double c = std::cos(yaw_world + *tm.yaw), s = std::sin(yaw_world + *tm.yaw);
    const Eigen::Vector3d& n = *tm.velocity_ned;
    const double vx = n.x(), vy = -n.y();
    *v = Eigen::Vector3d(c * vx - s * vy, s * vx + c * vy, -n.z());
    used_velocity_ = true;
    used_received_ = tm.received;
    used_ned_ = n;
    return true;
  }

  const Step& push_filter(const PoseEstimate& raw, const FilterInput* input = nullptr) {
    Measurement m;
    m.t = raw.t;
    const PoseXyzYaw v = raw.xyz_yaw();
    m.z = Vector4(v.x, v.y, v.z, v.yaw);
    Matrix4 cov;
    if (raw.covariance) {
      for (int a = 0; a < kAxes; ++a)
        for (int b = 0; b < kAxes; ++b) cov(a, b) = (*raw.covariance)(kPoseIndex[a], kPoseIndex[b]);
    }
    m.r = measurement_noise(noise_, raw.covariance ? &cov : nullptr);
    if (input) {
      m.input = std::move(pending_);
      pending_.clear();
      if (filter_->started() && telemetry_velocity(*input, v.yaw, &m.velocity)) {
        m.has_velocity = true;
        m.velocity_r = Eigen::Matrix3d::Identity() * velocity_sigma_ * velocity_sigma_;
      }
    }
    try {
      return filter_->push(m);
    } catch (const std::invalid_argument& e) {
      throw StageError(stage_, e.what());
    }
  }

  PoseEstimate output(const PoseEstimate& raw, const Step& step, const Eigen::VectorXd& x,
                      const Eigen::MatrixXd& p) const {
    PoseEstimate out = raw;
    const Vector4 pos = filter_->positions(x);
    // Roll and pitch are not filtered: they pass through from the raw pose.
    out.world_from_body = with_xyz_yaw(raw.world_from_body, {pos(0), pos(1), pos(2), wrap_pi(pos(3))});
    // The state's rate: map-guided tracking extrapolates the next frame's pose with it.
    out.velocity = filter_->velocities(x);
    const Matrix4 pc = filter_->position_covariance(p);
    Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
    for (int a = 0; a < kAxes; ++a)
      for (int b = 0; b < kAxes; ++b) c(kPoseIndex[a], kPoseIndex[b]) = pc(a, b);
    if (raw.covariance) {
      c.block<2, 2>(3, 3) = raw.covariance->block<2, 2>(3, 3);
    } else {
      c(3, 3) = c(4, 4) = noise_.sigma(3) * noise_.sigma(3);
    }
    out.covariance = c;
    if (step.kind == StepKind::kGated) {
      out.reason = "gated (NIS " + text(std::round(step.nis * 10.0) / 10.0) + " > " +
                   text(filter_->options().gate_chi2) + "): prediction";
    }
    return out;
  }

  void write_record(const PoseEstimate& raw) {
    RecordRow r;
    r.t = raw.t;
    r.valid = raw.valid;
    if (raw.valid) {
      const PoseXyzYaw v = raw.xyz_yaw();
      r.z = Vector4(v.x, v.y, v.z, v.yaw);
      if (raw.covariance) {
        r.has_cov = true;
        for (int a = 0; a < kAxes; ++a)
          for (int b = 0; b < kAxes; ++b) r.cov(a, b) = (*raw.covariance)(kPoseIndex[a], kPoseIndex[b]);
      }
    }
    record_ << record_line(r) << "\n";
  }

  std::string stage_ = "filter";
  bool smoother_ = false;
  std::uint64_t pushed_ = 0;  // run index of the next estimate
  // control_input: commanded_acceleration.
  std::shared_ptr<CommandedAccelerationChannel> channel_;
  std::uint64_t delay_ = 7;
  std::optional<double> last_frame_t_;   // the previous frame's time (valid pose or not)
  std::vector<InputSegment> pending_;    // the input since the last filter step
  // use_telemetry_velocity.
  bool use_velocity_ = false;
  double velocity_sigma_ = 0.1, velocity_max_age_s_ = 0.25;
  bool used_velocity_ = false;
  std::chrono::steady_clock::time_point used_received_{};
  Eigen::Vector3d used_ned_ = Eigen::Vector3d::Zero();
  double predict_s_ = 0.0;
  NoiseOptions noise_;
  std::unique_ptr<KalmanFilter> filter_;
  std::vector<PoseEstimate> held_;
  std::ofstream record_;
};

}  // namespace
}  // namespace yolotag::kalman

YOLOTAG_PLUGIN(yolotag::kalman::KalmanStage, "kalman", yolotag::PluginKind::kFilter, "1.0.0",
               "Kalman filter (CV/CA) on x, y, z, yaw: gating, gaps, latency compensation; "
               "or an offline RTS smoother",
               yolotag::kNeedsNothing)
