// The `kalman` filter stage: a constant-velocity or constant-acceleration Kalman filter on
// x, y, z and yaw of the body pose, causal (with gating, gap handling and latency
// compensation) or as an offline Rauch-Tung-Striebel smoother. Rules in README.md; the filter
// itself is src/kalman_core.* (shared with the tests and tools/kalman_tune).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "kalman_core.hpp"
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

  std::vector<PoseEstimate> push(const PoseEstimate& raw) override {
    if (record_.is_open()) write_record(raw);
    if (smoother_) {
      held_.push_back(raw);
      return {};
    }
    if (!raw.valid) return {raw};  // a gap: passed on; the state waits, the next step predicts over it
    const Step& step = push_filter(raw);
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
  const Step& push_filter(const PoseEstimate& raw) {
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
