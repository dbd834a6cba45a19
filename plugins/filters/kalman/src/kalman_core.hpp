#pragma once
// The Kalman filter and Rauch-Tung-Striebel smoother behind the `kalman` plugin, free of the
// plugin runtime so that the plugin, its tests and the tuning tool share one implementation.
//
// State: four independent axes (x, y, z in metres, yaw in radians, unwrapped), each with a
// constant-velocity [p, v] or constant-acceleration [p, v, a] model; stored axis-major, so
// axis k's position is element k * order. Process noise is the continuous white-noise model
// (Bar-Shalom, Li & Kirubarajan 2001, 6.2): white acceleration (CV) or white jerk (CA) of
// power spectral density q = sigma^2, integrated exactly over each step; it does not depend
// on the frame rate, and over a gap it grows the covariance as the model says it should.
// Measurement: the four positions, with a full 4x4 noise covariance (the pose's own, or a
// configured diagonal); optionally also the velocity of x, y, z (a vehicle's telemetry).
// Optional known input (constant velocity only): the acceleration of x, y, z over the interval
// since the last step, piecewise constant (a controller's commanded acceleration), with a
// linear drag on the axes it is known for: v' = u - drag v.

#include <array>
#include <string>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace yolotag::kalman {

enum class Model { kConstantVelocity, kConstantAcceleration };

constexpr int kAxes = 4;  // x, y, z, yaw
using Vector4 = Eigen::Matrix<double, 4, 1>;
using Matrix4 = Eigen::Matrix<double, 4, 4>;

struct Options {
  Model model = Model::kConstantVelocity;
  // sqrt of the PSD of the white acceleration (CV, m/s^2/sqrt(Hz); rad for yaw) or jerk (CA),
  // per axis x, y, z, yaw.
  std::array<double, kAxes> process_sigma{{0.5, 0.5, 0.5, 0.5}};
  // Chi-square threshold on the normalised innovation squared (4 dof); <= 0 disables gating.
  double gate_chi2 = 0.0;  // off; 18.47: P(chi2_4 > 18.47) = 0.001
  // After this many consecutive gated measurements the next one re-anchors the filter: the
  // position restarts at the measurement, the velocity (and acceleration) estimates are kept with
  // their variance reset to the start prior. A run of gated poses is either a jump (a wrong
  // start, a changed map) or a manoeuvre the model did not expect (the rectangular eight's
  // corners with a low process noise); in both the measurements are right, and coasting on the
  // prediction for long costs more than an outlier (15 frames coasted at a corner: 30 cm).
  int max_consecutive_gated = 3;
  double max_gap_s = 0.5;  // a longer interval between accepted poses restarts the filter
  // Prior standard deviations of the derivatives at a (re)start (position: the measurement's).
  double init_velocity_sigma = 1.0;       // m/s and rad/s
  double init_acceleration_sigma = 2.0;   // m/s^2 and rad/s^2 (CA only)

  int order() const { return model == Model::kConstantVelocity ? 2 : 3; }
  int dim() const { return kAxes * order(); }
};

// The known acceleration over one piece of the interval between two steps.
struct InputSegment {
  double dt = 0.0;                             // s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // m/s^2, x, y, z
  bool xy = false, z = false;                   // which axes are known (the others: no input)
  double drag_per_s = 0.0;                      // on the known axes
};

struct Measurement {
  double t = 0.0;
  Vector4 z = Vector4::Zero();  // x, y, z, yaw (yaw in (-pi, pi]; compared modulo 2 pi)
  Matrix4 r = Matrix4::Identity();
  // Known input since the previous step, in time order; its durations add up to the interval
  // (checked). Empty: none. Ignored at a (re)start.
  std::vector<InputSegment> input;
  // A velocity measurement of x, y, z (m/s) and its noise covariance, applied after the
  // position update (sequentially: the noises are independent) on an update, not at a start.
  bool has_velocity = false;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Matrix3d velocity_r = Eigen::Matrix3d::Identity();
};

enum class StepKind { kStart, kUpdate, kGated };

// One accepted or gated measurement, with everything the smoother needs.
struct Step {
  StepKind kind = StepKind::kStart;
  double t = 0.0;
  Eigen::VectorXd x_pred, x;  // predicted (before the measurement) and filtered state
  Eigen::MatrixXd p_pred, p;
  Eigen::MatrixXd f;          // transition from the previous step to this one
  Vector4 innovation = Vector4::Zero();  // yaw wrapped
  Matrix4 s = Matrix4::Zero();           // innovation covariance
  double nis = 0.0;                      // innovation' S^-1 innovation (0 at a start)
  bool velocity_used = false;            // a velocity measurement was applied
  double velocity_nis = 0.0;             // its NIS (3 dof)
};

class KalmanFilter {
 public:
  explicit KalmanFilter(Options options);  // throws std::invalid_argument on a bad option

  // Processes one measurement: a start (first one, after a gap longer than max_gap_s, or after
  // max_consecutive_gated), an update, or a gated prediction. Times must not decrease.
  const Step& push(const Measurement& m);
  bool started() const { return started_; }
  const Step& last() const { return last_; }
  const Options& options() const { return options_; }

  // The state and covariance extrapolated `dt` seconds past the last step (latency
  // compensation): x' = F x, P' = F P F' + Q.
  void extrapolate(double dt, Eigen::VectorXd* x, Eigen::MatrixXd* p) const;

  // Position part (x, y, z, yaw) of a state and covariance.
  Vector4 positions(const Eigen::VectorXd& x) const;
  // Rate part (d/dt of x, y, z, yaw) of a state.
  Vector4 velocities(const Eigen::VectorXd& x) const;
  Matrix4 position_covariance(const Eigen::MatrixXd& p) const;

  Eigen::MatrixXd transition(double dt) const;
  // The transition over a known input's segments and the input's contribution to the state:
  // x' = F x + b.
  void transition_with_input(const std::vector<InputSegment>& input, Eigen::MatrixXd* f,
                             Eigen::VectorXd* b) const;
  Eigen::MatrixXd process_noise(double dt) const;

 private:
  Step start(const Measurement& m, const Step* keep_derivatives = nullptr);
  void update_velocity(const Measurement& m, Step* s) const;

  Options options_;
  bool started_ = false;
  int gated_run_ = 0;
  Step last_;
};

// Rauch-Tung-Striebel smoothing of one segment (a start and the steps after it, in order):
// returns the smoothed states and covariances, one per step.
void rts_smooth(const std::vector<Step>& steps, std::vector<Eigen::VectorXd>* xs,
                std::vector<Eigen::MatrixXd>* ps);

// -log likelihood of the innovations of one step, robust: the NIS is clipped at `clip` so an
// outlier costs as much as a measurement on the gate, and the fit cannot gain by gating.
double innovation_nll(const Step& step, double clip);

double wrap_pi(double a);

// Measurement noise of one pose: the solver's covariance of (x, y, z, yaw), scaled, when it is
// given and usable (finite, positive definite); otherwise the configured diagonal.
struct NoiseOptions {
  bool use_pose_covariance = true;
  double covariance_scale = 1.0;          // multiplies the solver's variances
  Vector4 sigma{0.01, 0.01, 0.03, 0.01};  // fallback standard deviations: m, m, m, rad
};
Matrix4 measurement_noise(const NoiseOptions& options, const Matrix4* pose_covariance);

// One raw input as the plugin records it (record_path) and the tuning tool reads it back:
//   t,valid,x,y,z,yaw,has_cov,c00,c01,...,c33  (the pose's 4x4 covariance of x, y, z, yaw)
struct RecordRow {
  double t = 0.0;
  bool valid = false;
  Vector4 z = Vector4::Zero();
  bool has_cov = false;
  Matrix4 cov = Matrix4::Zero();
};
std::string record_header();
std::string record_line(const RecordRow& row);
// Throws std::runtime_error naming the file and line on a malformed row.
std::vector<RecordRow> read_record(const std::string& path);

}  // namespace yolotag::kalman
