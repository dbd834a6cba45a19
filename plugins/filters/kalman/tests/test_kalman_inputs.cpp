// The core's optional inputs on synthetic data: a known acceleration input (with drag) drawn
// from the model itself removes the lag that the same process noise has without it and keeps
// the NIS within its chi-square bounds; segments compose and are checked; a velocity
// measurement reduces the velocity error; determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>

#include "kalman_core.hpp"

using namespace yolotag::kalman;

namespace {

// Chi-square quantile by the Wilson-Hilferty approximation (accurate to < 1 % for dof >= 100).
double chi2_quantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

constexpr double kDt = 1.0 / 30.0;
constexpr double kDrag = 0.55;

Options cv(double q_xy) {
  Options o;
  o.model = Model::kConstantVelocity;
  o.process_sigma = {q_xy, q_xy, 0.05, 0.05};
  o.gate_chi2 = 0.0;
  return o;
}

Matrix4 noise() { return Vector4(0.004 * 0.004, 0.004 * 0.004, 0.01 * 0.01, 0.003 * 0.003).asDiagonal(); }

// The acceleration flown over frame interval i: an eight's worth of manoeuvring, 1-2 m/s^2.
InputSegment input_of(int i) {
  const double t = i * kDt;
  InputSegment s;
  s.dt = kDt;
  s.a = Eigen::Vector3d(2.0 * std::sin(1.3 * t), 1.5 * std::cos(2.1 * t), 0.0);
  s.xy = true;
  s.drag_per_s = kDrag;
  return s;
}

struct Flight {
  std::vector<Measurement> m;       // with the input (each: the interval before it)
  std::vector<Eigen::VectorXd> x;   // true states
};

// Drawn from the model with the input: x' = F x + b + w, w ~ Q; measurements with noise().
Flight simulate(const Options& o, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  KalmanFilter model(o);
  const Eigen::MatrixXd lq = model.process_noise(kDt).llt().matrixL();
  const Matrix4 lr = noise().llt().matrixL();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(o.dim());
  x(4) = 1.0;  // z
  Flight f;
  for (int i = 0; i < n; ++i) {
    Measurement m;
    m.t = i * kDt;
    if (i > 0) {
      m.input = {input_of(i)};
      Eigen::MatrixXd tf;
      Eigen::VectorXd b;
      model.transition_with_input(m.input, &tf, &b);
      Eigen::VectorXd w(o.dim());
      for (int k = 0; k < o.dim(); ++k) w(k) = g(rng);
      x = tf * x + b + lq * w;
    }
    Vector4 e;
    for (int k = 0; k < 4; ++k) e(k) = g(rng);
    m.z = model.positions(x) + lr * e;
    m.r = noise();
    f.m.push_back(m);
    f.x.push_back(x);
  }
  return f;
}

struct Result {
  double rmse_xy = 0.0, nis = 0.0, dof = 0.0;
  std::vector<Eigen::VectorXd> states;
};

Result run(const Options& o, const Flight& f, bool with_input) {
  KalmanFilter k(o);
  Result r;
  double se = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < f.m.size(); ++i) {
    Measurement m = f.m[i];
    if (!with_input) m.input.clear();
    const Step& s = k.push(m);
    r.states.push_back(s.x);
    if (i < 30) continue;  // the start-up transient
    const Vector4 p = k.positions(s.x), t = k.positions(f.x[i]);
    se += (p.head<2>() - t.head<2>()).squaredNorm();
    ++count;
    r.nis += s.nis;
    r.dof += 4.0;
  }
  r.rmse_xy = std::sqrt(se / count);
  return r;
}

}  // namespace

TEST(KalmanInputs, KnownAccelerationRemovesTheLagAndKeepsNisInBounds) {
  // Low process noise: what a filter tuned for smoothness has. Without the input the
  // manoeuvres are model errors it lags behind; with it the model is right again.
  const Options o = cv(0.05);
  const Flight f = simulate(o, 3000, 11);
  const Result with = run(o, f, true), without = run(o, f, false);
  EXPECT_LT(with.rmse_xy, 0.5 * without.rmse_xy)
      << "with " << with.rmse_xy << " m, without " << without.rmse_xy << " m";
  EXPECT_GT(with.nis, chi2_quantile(with.dof, -2.576)) << "NIS below the 99 % chi-square interval";
  EXPECT_LT(with.nis, chi2_quantile(with.dof, 2.576)) << "NIS above the 99 % chi-square interval";
  // The bound can fail: without the input the same filter is far outside it.
  EXPECT_GT(without.nis, chi2_quantile(without.dof, 2.576));
  // Determinism: the same data give bit-identical states.
  const Result again = run(o, f, true);
  ASSERT_EQ(again.states.size(), with.states.size());
  for (std::size_t i = 0; i < with.states.size(); ++i) ASSERT_EQ(again.states[i], with.states[i]) << i;
}

TEST(KalmanInputs, SegmentsComposeAndAreChecked) {
  const Options o = cv(0.5);
  const KalmanFilter k(o);
  InputSegment whole = input_of(5);
  whole.dt = 0.1;
  InputSegment half = whole;
  half.dt = 0.05;
  Eigen::MatrixXd f1, f2;
  Eigen::VectorXd b1, b2;
  k.transition_with_input({whole}, &f1, &b1);
  k.transition_with_input({half, half}, &f2, &b2);
  EXPECT_TRUE(f1.isApprox(f2, 1e-12));
  EXPECT_TRUE(b1.isApprox(b2, 1e-12));
  // Without drag: p += u dt^2 / 2, v += u dt on the known axes; nothing on the others.
  InputSegment plain = whole;
  plain.drag_per_s = 0.0;
  k.transition_with_input({plain}, &f1, &b1);
  EXPECT_NEAR(b1(0), 0.5 * plain.a.x() * 0.01, 1e-15);
  EXPECT_NEAR(b1(1), plain.a.x() * 0.1, 1e-15);
  EXPECT_EQ(b1(4), 0.0);
  EXPECT_TRUE(f1.isApprox(k.transition(0.1)));

  KalmanFilter filter(o);
  Measurement m;
  m.r = noise();
  filter.push(m);
  m.t = 0.1;
  m.input = {half};  // 0.05 s of input for a 0.1 s interval
  EXPECT_THROW(filter.push(m), std::invalid_argument);
  Options ca = o;
  ca.model = Model::kConstantAcceleration;
  EXPECT_THROW(KalmanFilter(ca).transition_with_input({half}, &f1, &b1), std::invalid_argument);
}

TEST(KalmanInputs, VelocityMeasurementReducesTheVelocityError) {
  // A flight drawn from the model (with its input) with 2 cm position noise, and a 5 Hz
  // velocity report of 3 cm/s.
  Options o = cv(0.1);
  const Flight f = simulate(o, 2400, 5);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g;
  // RMS velocity error over all frames, and (*at_reports) over the frames with a report.
  auto velocity_rmse = [&](bool with_velocity, double* vnis, int* reports, double* at_reports) {
    KalmanFilter k(o);
    double se = 0.0, se_r = 0.0;
    int count = 0, count_r = 0;
    *vnis = 0.0;
    *reports = 0;
    std::mt19937_64 noise_rng(3);
    for (std::size_t i = 0; i < f.m.size(); ++i) {
      Measurement m = f.m[i];
      m.r = Vector4(0.02 * 0.02, 0.02 * 0.02, 0.02 * 0.02, 0.003 * 0.003).asDiagonal();
      for (int a = 0; a < 3; ++a) m.z(a) = k.positions(f.x[i])(a) + 0.02 * g(noise_rng);
      const Eigen::Vector3d truth(f.x[i](1), f.x[i](3), f.x[i](5));
      if (with_velocity && i % 6 == 0) {
        m.has_velocity = true;
        // z first: the order gcc gave the draws as one call's arguments (C++ leaves it open).
        const double vz = g(rng), vy = g(rng), vx = g(rng);
        m.velocity = truth + 0.03 * Eigen::Vector3d(vx, vy, vz);
        m.velocity_r = Eigen::Matrix3d::Identity() * 0.03 * 0.03;
      }
      const Step& s = k.push(m);
      if (s.velocity_used) {
        *vnis += s.velocity_nis;
        ++*reports;
      }
      if (i < 30) continue;
      const double e2 = (k.velocities(s.x).head<3>() - truth).squaredNorm();
      se += e2;
      ++count;
      if (i % 6 == 0) se_r += e2, ++count_r;
    }
    *at_reports = std::sqrt(se_r / count_r);
    return std::sqrt(se / count);
  };
  double vnis = 0.0, none = 0.0;
  int reports = 0, zero = 0;
  double with_r = 0.0, without_r = 0.0;
  const double with = velocity_rmse(true, &vnis, &reports, &with_r);
  const double without = velocity_rmse(false, &none, &zero, &without_r);
  EXPECT_EQ(zero, 0);
  EXPECT_EQ(reports, 400 - 1);  // every 6th frame but the start
  // The model's velocity is a random walk: between two reports it drifts again, so the gain is
  // largest at the reports and smaller on average.
  EXPECT_LT(with_r, 0.6 * without_r) << "at the reports: with " << with_r << " m/s, without " << without_r;
  EXPECT_LT(with, 0.85 * without) << "with " << with << " m/s, without " << without << " m/s";
  EXPECT_GT(vnis, chi2_quantile(3.0 * reports, -2.576));
  EXPECT_LT(vnis, chi2_quantile(3.0 * reports, 2.576));
}
