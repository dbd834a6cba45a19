#include "kalman_core.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace yolotag::kalman {

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

KalmanFilter::KalmanFilter(Options options) : options_(options) {
  for (int k = 0; k < kAxes; ++k) {
    if (!(options_.process_sigma[k] > 0.0) || !std::isfinite(options_.process_sigma[k])) {
      throw std::invalid_argument("process sigma of axis " + std::to_string(k) + " is " +
                                  std::to_string(options_.process_sigma[k]) + "; it must be > 0");
    }
  }
  if (!(options_.max_gap_s > 0.0)) throw std::invalid_argument("max_gap_s must be > 0");
  if (!(options_.init_velocity_sigma > 0.0) || !(options_.init_acceleration_sigma > 0.0)) {
    throw std::invalid_argument("initial sigmas must be > 0");
  }
  if (options_.max_consecutive_gated < 1) throw std::invalid_argument("max_consecutive_gated must be >= 1");
}

Eigen::MatrixXd KalmanFilter::transition(double dt) const {
  const int n = options_.order();
  Eigen::MatrixXd block = Eigen::MatrixXd::Identity(n, n);
  block(0, 1) = dt;
  if (n == 3) {
    block(0, 2) = 0.5 * dt * dt;
    block(1, 2) = dt;
  }
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(options_.dim(), options_.dim());
  for (int k = 0; k < kAxes; ++k) f.block(k * n, k * n, n, n) = block;
  return f;
}

void KalmanFilter::transition_with_input(const std::vector<InputSegment>& input, Eigen::MatrixXd* f,
                                         Eigen::VectorXd* b) const {
  if (options_.model != Model::kConstantVelocity)
    throw std::invalid_argument("a known input needs the constant-velocity model");
  const int dim = options_.dim();
  *f = Eigen::MatrixXd::Identity(dim, dim);
  *b = Eigen::VectorXd::Zero(dim);
  for (const InputSegment& seg : input) {
    // Per axis [p, v]: exact over the segment for v' = u - d v (d = 0: p += v dt + u dt^2 / 2,
    // v += u dt); the unknown axes (and yaw) keep the plain constant-velocity transition.
    Eigen::MatrixXd fi = transition(seg.dt);
    Eigen::VectorXd bi = Eigen::VectorXd::Zero(dim);
    for (int k = 0; k < 3; ++k) {
      if (!(k < 2 ? seg.xy : seg.z)) continue;
      const double d = seg.drag_per_s, dt = seg.dt, u = seg.a(k);
      double g1 = dt, bp = 0.5 * dt * dt, decay = 1.0;  // no drag
      if (d > 1e-9) {
        decay = std::exp(-d * dt);
        g1 = (1.0 - decay) / d;  // integral of exp(-d s) over the segment
        bp = (dt - g1) / d;
      }
      fi(2 * k, 2 * k + 1) = g1;
      fi(2 * k + 1, 2 * k + 1) = decay;
      bi(2 * k) = bp * u;
      bi(2 * k + 1) = g1 * u;
    }
    *f = fi * *f;
    *b = fi * *b + bi;
  }
}

Eigen::MatrixXd KalmanFilter::process_noise(double dt) const {
  const int n = options_.order();
  Eigen::MatrixXd block(n, n);
  const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
  if (n == 2) {  // white acceleration, integrated over dt
    block << d3 / 3.0, d2 / 2.0,
             d2 / 2.0, dt;
  } else {       // white jerk
    block << d5 / 20.0, d4 / 8.0, d3 / 6.0,
             d4 / 8.0,  d3 / 3.0, d2 / 2.0,
             d3 / 6.0,  d2 / 2.0, dt;
  }
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(options_.dim(), options_.dim());
  for (int k = 0; k < kAxes; ++k) {
    const double s = options_.process_sigma[k];
    q.block(k * n, k * n, n, n) = s * s * block;
  }
  return q;
}

Vector4 KalmanFilter::positions(const Eigen::VectorXd& x) const {
  const int n = options_.order();
  Vector4 v;
  for (int k = 0; k < kAxes; ++k) v(k) = x(k * n);
  return v;
}

Vector4 KalmanFilter::velocities(const Eigen::VectorXd& x) const {
  const int n = options_.order();
  Vector4 v;
  for (int k = 0; k < kAxes; ++k) v(k) = x(k * n + 1);
  return v;
}

Matrix4 KalmanFilter::position_covariance(const Eigen::MatrixXd& p) const {
  const int n = options_.order();
  Matrix4 m;
  for (int a = 0; a < kAxes; ++a)
    for (int b = 0; b < kAxes; ++b) m(a, b) = p(a * n, b * n);
  return m;
}

Step KalmanFilter::start(const Measurement& m, const Step* keep_derivatives) {
  const int n = options_.order();
  Step s;
  s.kind = StepKind::kStart;
  s.t = m.t;
  s.x = Eigen::VectorXd::Zero(options_.dim());
  s.p = Eigen::MatrixXd::Zero(options_.dim(), options_.dim());
  for (int a = 0; a < kAxes; ++a) {
    s.x(a * n) = m.z(a);
    for (int b = 0; b < kAxes; ++b) s.p(a * n, b * n) = m.r(a, b);
    s.p(a * n + 1, a * n + 1) = options_.init_velocity_sigma * options_.init_velocity_sigma;
    if (n == 3) s.p(a * n + 2, a * n + 2) = options_.init_acceleration_sigma * options_.init_acceleration_sigma;
    if (keep_derivatives) {
      for (int d = 1; d < n; ++d) s.x(a * n + d) = keep_derivatives->x(a * n + d);
    }
  }
  // A start has no predecessor: the smoother treats it as the first step of a segment.
  s.x_pred = s.x;
  s.p_pred = s.p;
  s.f = Eigen::MatrixXd::Identity(options_.dim(), options_.dim());
  return s;
}

const Step& KalmanFilter::push(const Measurement& m) {
  if (started_ && m.t < last_.t) {
    throw std::invalid_argument("measurement time " + std::to_string(m.t) + " s is before the last one, " +
                                std::to_string(last_.t) + " s");
  }
  if (started_ && gated_run_ >= options_.max_consecutive_gated && m.t - last_.t <= options_.max_gap_s) {
    const Step previous = last_;
    last_ = start(m, &previous);  // re-anchor: the velocity survives
    gated_run_ = 0;
    return last_;
  }
  if (!started_ || m.t - last_.t > options_.max_gap_s) {
    last_ = start(m);
    started_ = true;
    gated_run_ = 0;
    return last_;
  }
  const int n = options_.order();
  const double dt = m.t - last_.t;
  Step s;
  s.t = m.t;
  if (m.input.empty()) {
    s.f = transition(dt);
    s.x_pred = s.f * last_.x;
  } else {
    double sum = 0.0;
    for (const InputSegment& seg : m.input) {
      if (!(seg.dt >= 0.0)) throw std::invalid_argument("an input segment has a negative duration");
      sum += seg.dt;
    }
    if (std::abs(sum - dt) > 1e-6 * std::max(1.0, dt)) {
      throw std::invalid_argument("the input segments last " + std::to_string(sum) +
                                  " s; the interval since the last step is " + std::to_string(dt) + " s");
    }
    Eigen::VectorXd b;
    transition_with_input(m.input, &s.f, &b);
    s.x_pred = s.f * last_.x + b;
  }
  s.p_pred = s.f * last_.p * s.f.transpose() + process_noise(dt);
  // H selects each axis' position; the yaw innovation is wrapped so the state's unwrapped yaw
  // follows a measurement crossing +-pi without a 2 pi step.
  const Vector4 pred = positions(s.x_pred);
  s.innovation = m.z - pred;
  s.innovation(3) = wrap_pi(s.innovation(3));
  s.s = position_covariance(s.p_pred) + m.r;
  const Eigen::LDLT<Matrix4> ldlt(s.s);
  s.nis = s.innovation.dot(ldlt.solve(s.innovation));
  if (options_.gate_chi2 > 0.0 && s.nis > options_.gate_chi2) {
    s.kind = StepKind::kGated;
    s.x = s.x_pred;
    s.p = s.p_pred;
    ++gated_run_;
  } else {
    s.kind = StepKind::kUpdate;
    // K = P H' S^-1; P H' is the columns of P at the position indices.
    Eigen::MatrixXd pht(options_.dim(), kAxes);
    for (int a = 0; a < kAxes; ++a) pht.col(a) = s.p_pred.col(a * n);
    const Eigen::MatrixXd k = ldlt.solve(pht.transpose()).transpose();
    s.x = s.x_pred + k * s.innovation;
    // Joseph form: stays symmetric positive definite under rounding.
    Eigen::MatrixXd ikh = Eigen::MatrixXd::Identity(options_.dim(), options_.dim());
    for (int a = 0; a < kAxes; ++a) ikh.col(a * n) -= k.col(a);
    s.p = ikh * s.p_pred * ikh.transpose() + k * m.r * k.transpose();
    gated_run_ = 0;
    if (m.has_velocity) update_velocity(m, &s);
  }
  last_ = std::move(s);
  return last_;
}

void KalmanFilter::update_velocity(const Measurement& m, Step* s) const {
  // H selects the velocities of x, y and z; a second update on the position-updated state.
  const int n = options_.order();
  const int dim = options_.dim();
  Eigen::Vector3d pred;
  Eigen::MatrixXd pht(dim, 3);
  Eigen::Matrix3d hph;
  for (int a = 0; a < 3; ++a) {
    pred(a) = s->x(a * n + 1);
    pht.col(a) = s->p.col(a * n + 1);
    for (int b = 0; b < 3; ++b) hph(a, b) = s->p(a * n + 1, b * n + 1);
  }
  const Eigen::Vector3d innovation = m.velocity - pred;
  const Eigen::Matrix3d sv = hph + m.velocity_r;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(sv);
  s->velocity_nis = innovation.dot(ldlt.solve(innovation));
  const Eigen::MatrixXd k = ldlt.solve(pht.transpose()).transpose();
  s->x += k * innovation;
  Eigen::MatrixXd ikh = Eigen::MatrixXd::Identity(dim, dim);
  for (int a = 0; a < 3; ++a) ikh.col(a * n + 1) -= k.col(a);
  s->p = ikh * s->p * ikh.transpose() + k * m.velocity_r * k.transpose();
  s->velocity_used = true;
}

void KalmanFilter::extrapolate(double dt, Eigen::VectorXd* x, Eigen::MatrixXd* p) const {
  const Eigen::MatrixXd f = transition(dt);
  *x = f * last_.x;
  *p = f * last_.p * f.transpose() + process_noise(dt);
}

void rts_smooth(const std::vector<Step>& steps, std::vector<Eigen::VectorXd>* xs,
                std::vector<Eigen::MatrixXd>* ps) {
  const std::size_t n = steps.size();
  xs->assign(n, Eigen::VectorXd());
  ps->assign(n, Eigen::MatrixXd());
  if (n == 0) return;
  (*xs)[n - 1] = steps[n - 1].x;
  (*ps)[n - 1] = steps[n - 1].p;
  for (std::size_t i = n - 1; i-- > 0;) {
    const Step& next = steps[i + 1];
    // C = P_i F' P_pred(i+1)^-1, via a solve with the symmetric P_pred.
    const Eigen::MatrixXd pf = steps[i].p * next.f.transpose();
    const Eigen::MatrixXd c = next.p_pred.ldlt().solve(pf.transpose()).transpose();
    (*xs)[i] = steps[i].x + c * ((*xs)[i + 1] - next.x_pred);
    (*ps)[i] = steps[i].p + c * ((*ps)[i + 1] - next.p_pred) * c.transpose();
  }
}

double innovation_nll(const Step& step, double clip) {
  if (step.kind == StepKind::kStart) return 0.0;
  const Eigen::LDLT<Matrix4> ldlt(step.s);
  const double logdet = ldlt.vectorD().array().log().sum();
  const double nis = clip > 0.0 ? std::min(step.nis, clip) : step.nis;
  return 0.5 * (logdet + nis + kAxes * std::log(2.0 * M_PI));
}

Matrix4 measurement_noise(const NoiseOptions& options, const Matrix4* pose_covariance) {
  if (options.use_pose_covariance && pose_covariance && pose_covariance->allFinite()) {
    const Matrix4 r = options.covariance_scale * 0.5 * (*pose_covariance + pose_covariance->transpose());
    const Eigen::LLT<Matrix4> llt(r);
    if (llt.info() == Eigen::Success) return r;
  }
  return options.sigma.array().square().matrix().asDiagonal();
}

std::string record_header() {
  std::string h = "t,valid,x,y,z,yaw,has_cov";
  for (int a = 0; a < kAxes; ++a)
    for (int b = 0; b < kAxes; ++b) h += ",c" + std::to_string(a) + std::to_string(b);
  return h;
}

std::string record_line(const RecordRow& row) {
  std::ostringstream o;
  o.precision(17);
  o << row.t << ',' << (row.valid ? 1 : 0);
  for (int a = 0; a < kAxes; ++a) o << ',' << row.z(a);
  o << ',' << (row.has_cov ? 1 : 0);
  for (int a = 0; a < kAxes; ++a)
    for (int b = 0; b < kAxes; ++b) o << ',' << row.cov(a, b);
  return o.str();
}

std::vector<RecordRow> read_record(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line != record_header()) {
    throw std::runtime_error(path + ":1: not a kalman record (header must be " + record_header() + ")");
  }
  std::vector<RecordRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    std::vector<double> v;
    std::stringstream s(line);
    std::string cell;
    try {
      while (std::getline(s, cell, ',')) v.push_back(std::stod(cell));
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": not a number: '" + cell + "'");
    }
    if (v.size() != 7 + kAxes * kAxes) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + std::to_string(v.size()) +
                               " fields, expected " + std::to_string(7 + kAxes * kAxes));
    }
    RecordRow r;
    r.t = v[0];
    r.valid = v[1] != 0.0;
    for (int a = 0; a < kAxes; ++a) r.z(a) = v[2 + a];
    r.has_cov = v[6] != 0.0;
    for (int a = 0; a < kAxes; ++a)
      for (int b = 0; b < kAxes; ++b) r.cov(a, b) = v[7 + a * kAxes + b];
    rows.push_back(r);
  }
  return rows;
}

}  // namespace yolotag::kalman
