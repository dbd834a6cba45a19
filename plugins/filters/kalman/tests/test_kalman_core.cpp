// The filter core against an independent numpy implementation (tests/gen_reference.py), and
// statistically on data drawn from its own model: innovations white, NIS within chi-square
// bounds; gating, yaw across +-pi, gaps, restarts, smoother, determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "kalman_core.hpp"

using namespace yolotag::kalman;

namespace {

struct RefStep {
  Measurement m;
  Vector4 filt, filt_var, smooth, smooth_var;
};
struct RefCase {
  int order = 2;
  std::array<double, 4> sigma{};
  std::vector<RefStep> steps;
};

std::vector<RefCase> load_reference() {
  std::ifstream in(std::string(YOLOTAG_SOURCE_DIR) + "/plugins/filters/kalman/tests/data/reference.txt");
  std::vector<RefCase> cases;
  std::string line;
  int left = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    if (left == 0) {
      std::string word;
      RefCase c;
      s >> word >> c.order >> c.sigma[0] >> c.sigma[1] >> c.sigma[2] >> c.sigma[3] >> left;
      cases.push_back(c);
      continue;
    }
    RefStep r;
    s >> r.m.t;
    for (int a = 0; a < 4; ++a) s >> r.m.z(a);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) s >> r.m.r(a, b);
    for (Vector4* v : {&r.filt, &r.filt_var, &r.smooth, &r.smooth_var})
      for (int a = 0; a < 4; ++a) s >> (*v)(a);
    cases.back().steps.push_back(r);
    --left;
  }
  return cases;
}

Options options_for(const RefCase& c) {
  Options o;
  o.model = c.order == 2 ? Model::kConstantVelocity : Model::kConstantAcceleration;
  o.process_sigma = c.sigma;
  o.gate_chi2 = 0.0;
  return o;
}

// Chi-square quantile by the Wilson-Hilferty approximation (accurate to < 1 % for dof >= 100).
double chi2_quantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

// A flight drawn from the CV model itself with R known: the filter is then optimal, so its
// innovations must be white with NIS ~ chi2(4).
struct Synthetic {
  std::vector<Measurement> m;
  std::vector<Vector4> truth;
};
Synthetic simulate(const Options& o, const Matrix4& r, int n, double dt, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  KalmanFilter model(o);
  const Eigen::MatrixXd f = model.transition(dt);
  const Eigen::MatrixXd lq = model.process_noise(dt).llt().matrixL();
  const Matrix4 lr = r.llt().matrixL();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(o.dim());
  x(o.order() * 2) = 1.0;  // z = 1 m
  Synthetic s;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      Eigen::VectorXd w(o.dim());
      for (int k = 0; k < o.dim(); ++k) w(k) = g(rng);
      x = f * x + lq * w;
    }
    const Vector4 p = model.positions(x);
    Vector4 e;
    for (int k = 0; k < 4; ++k) e(k) = g(rng);
    Measurement m;
    m.t = i * dt;
    m.z = p + lr * e;
    m.z(3) = wrap_pi(m.z(3));
    m.r = r;
    s.m.push_back(m);
    s.truth.push_back(p);
  }
  return s;
}

Matrix4 some_r() {
  Matrix4 r = Vector4(0.01 * 0.01, 0.01 * 0.01, 0.03 * 0.03, 0.01 * 0.01).asDiagonal();
  r(0, 2) = r(2, 0) = 0.5 * 0.01 * 0.03;  // correlated x-z, as a PnP solve gives
  return r;
}

}  // namespace

TEST(KalmanCore, MatchesNumpyReferenceFilterAndSmoother) {
  const auto cases = load_reference();
  ASSERT_EQ(cases.size(), 2u);
  for (const RefCase& c : cases) {
    ASSERT_EQ(c.steps.size(), 150u);
    KalmanFilter f(options_for(c));
    std::vector<Step> steps;
    for (std::size_t i = 0; i < c.steps.size(); ++i) {
      const Step& s = f.push(c.steps[i].m);
      EXPECT_EQ(s.kind, i == 0 ? StepKind::kStart : StepKind::kUpdate);
      steps.push_back(s);
      const Vector4 p = f.positions(s.x);
      const Matrix4 pc = f.position_covariance(s.p);
      for (int a = 0; a < 4; ++a) {
        ASSERT_NEAR(a == 3 ? wrap_pi(p(a) - c.steps[i].filt(a)) : p(a) - c.steps[i].filt(a), 0.0, 1e-9)
            << "order " << c.order << " step " << i << " axis " << a;
        ASSERT_NEAR(pc(a, a), c.steps[i].filt_var(a), 1e-9 * (1.0 + c.steps[i].filt_var(a)));
      }
    }
    std::vector<Eigen::VectorXd> xs;
    std::vector<Eigen::MatrixXd> ps;
    rts_smooth(steps, &xs, &ps);
    for (std::size_t i = 0; i < c.steps.size(); ++i) {
      const Vector4 p = f.positions(xs[i]);
      const Matrix4 pc = f.position_covariance(ps[i]);
      for (int a = 0; a < 4; ++a) {
        ASSERT_NEAR(a == 3 ? wrap_pi(p(a) - c.steps[i].smooth(a)) : p(a) - c.steps[i].smooth(a), 0.0, 1e-8)
            << "smoother, order " << c.order << " step " << i << " axis " << a;
        ASSERT_NEAR(pc(a, a), c.steps[i].smooth_var(a), 1e-8 * (1.0 + c.steps[i].smooth_var(a)));
        EXPECT_LE(pc(a, a), c.steps[i].filt_var(a) * (1 + 1e-9)) << "smoothing never adds variance";
      }
    }
  }
}

TEST(KalmanCore, InnovationsAreWhiteAndNisWithinChiSquareBounds) {
  for (Model model : {Model::kConstantVelocity, Model::kConstantAcceleration}) {
    Options o;
    o.model = model;
    o.process_sigma = {0.5, 0.5, 0.3, 0.4};
    o.gate_chi2 = 0.0;
    const int n = 3000;
    const auto syn = simulate(o, some_r(), n, 1.0 / 30.0, 42);
    KalmanFilter f(o);
    std::vector<Vector4> white;  // innovations whitened by S^-1/2
    double nis_sum = 0.0;
    for (const auto& m : syn.m) {
      const Step& s = f.push(m);
      if (s.kind != StepKind::kUpdate) continue;
      nis_sum += s.nis;
      const Matrix4 l = s.s.llt().matrixL();
      white.push_back(l.triangularView<Eigen::Lower>().solve(s.innovation));
    }
    // Skip the start-up transient (the prior on velocity is not the model's).
    const int skip = 30;
    double nis = 0.0;
    for (std::size_t i = skip; i < white.size(); ++i) nis += white[i].squaredNorm();
    const double dof = 4.0 * static_cast<double>(white.size() - skip);
    EXPECT_GT(nis, chi2_quantile(dof, -2.576)) << "NIS below the 99 % chi-square interval";
    EXPECT_LT(nis, chi2_quantile(dof, 2.576)) << "NIS above the 99 % chi-square interval";
    // Whiteness: the lag-k autocorrelation of each whitened channel within +-3.3/sqrt(N).
    const double m = static_cast<double>(white.size() - skip);
    for (int a = 0; a < 4; ++a) {
      for (int lag = 1; lag <= 5; ++lag) {
        double c0 = 0.0, ck = 0.0;
        for (std::size_t i = skip; i < white.size(); ++i) {
          c0 += white[i](a) * white[i](a);
          if (i >= skip + static_cast<std::size_t>(lag)) ck += white[i](a) * white[i - lag](a);
        }
        EXPECT_LT(std::abs(ck / c0), 3.3 / std::sqrt(m)) << "axis " << a << " lag " << lag;
      }
    }
    (void)nis_sum;
  }
}

TEST(KalmanCore, MistunedFilterFailsTheNisBound) {
  // The check above can fail: a filter told the measurements are 5x more precise than they
  // are has a mean NIS far above 4.
  Options o;
  o.process_sigma = {0.5, 0.5, 0.3, 0.4};
  o.gate_chi2 = 0.0;
  const auto syn = simulate(o, some_r(), 1000, 1.0 / 30.0, 7);
  KalmanFilter f(o);
  double nis = 0.0;
  int k = 0;
  for (auto m : syn.m) {
    m.r /= 25.0;
    const Step& s = f.push(m);
    if (s.kind == StepKind::kUpdate) {
      nis += s.nis;
      ++k;
    }
  }
  EXPECT_GT(nis / k, 8.0);
}

TEST(KalmanCore, GatingRejectsInjectedOutliers) {
  Options o;
  o.process_sigma = {0.5, 0.5, 0.3, 0.4};
  o.gate_chi2 = 18.47;
  auto syn = simulate(o, some_r(), 900, 1.0 / 30.0, 3);
  std::vector<int> outliers;
  for (int i = 60; i < 900; i += 37) {
    syn.m[i].z(2) += (i % 2 ? 0.25 : -0.20);  // 20-25 cm z jumps with a 3 cm sigma
    outliers.push_back(i);
  }
  KalmanFilter gated(o);
  Options off = o;
  off.gate_chi2 = 0.0;
  KalmanFilter plain(off);
  double err_gated = 0.0, err_plain = 0.0;  // squared z errors summed over the outlier frames
  int n_gated = 0;
  for (int i = 0; i < 900; ++i) {
    const Step& s = gated.push(syn.m[i]);
    const Step& p = plain.push(syn.m[i]);
    const bool is_outlier = std::find(outliers.begin(), outliers.end(), i) != outliers.end();
    if (s.kind == StepKind::kGated) ++n_gated;
    if (is_outlier) {
      EXPECT_EQ(s.kind, StepKind::kGated) << "outlier at " << i << " accepted, NIS " << s.nis;
      EXPECT_EQ(s.x, s.x_pred) << "a gated step keeps the prediction";
      err_gated += std::pow(gated.positions(s.x)(2) - syn.truth[i](2), 2);
      err_plain += std::pow(plain.positions(p.x)(2) - syn.truth[i](2), 2);
    }
  }
  EXPECT_LE(n_gated, static_cast<int>(outliers.size()) + 3) << "good poses gated";
  EXPECT_LT(err_gated, 0.25 * err_plain) << "the outliers pulled the gated filter";
}

// Two seconds of x moving at 0.3 m/s at 30 Hz; returns the last measurement (its r kept).
Measurement settle_at_constant_velocity(KalmanFilter& f) {
  Measurement m;
  m.r = some_r();
  for (int i = 0; i < 60; ++i) {
    m.t = i / 30.0;
    m.z(0) = 0.3 * m.t;
    f.push(m);
  }
  return m;
}

TEST(KalmanCore, ConsecutiveGatedPosesReanchorKeepingTheVelocity) {
  Options o;
  o.gate_chi2 = 18.47;
  o.max_consecutive_gated = 5;
  KalmanFilter f(o);
  Measurement m = settle_at_constant_velocity(f);
  const double v = f.last().x(1);
  EXPECT_NEAR(v, 0.3, 0.02);
  for (int i = 60; i < 65; ++i) {  // the world moved by 2 m (a wrong start, a changed map)
    m.t = i / 30.0;
    m.z(0) = 2.0 + 0.3 * m.t;
    EXPECT_EQ(f.push(m).kind, StepKind::kGated) << i;
  }
  m.t = 65 / 30.0;
  m.z(0) = 2.0 + 0.3 * m.t;
  const Step& s = f.push(m);
  EXPECT_EQ(s.kind, StepKind::kStart);
  EXPECT_DOUBLE_EQ(f.positions(s.x)(0), m.z(0));
  EXPECT_NEAR(s.x(1), v, 1e-3) << "a re-anchor keeps the velocity estimate";
  EXPECT_DOUBLE_EQ(s.p(1, 1), o.init_velocity_sigma * o.init_velocity_sigma);
  m.t += 1.0 / 30.0;
  m.z(0) = 2.0 + 0.3 * m.t;
  EXPECT_EQ(f.push(m).kind, StepKind::kUpdate);
}

TEST(KalmanCore, YawAcrossPiIsContinuous) {
  Options o;
  KalmanFilter f(o);
  Measurement m;
  m.r = some_r();
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    m.t = i / 30.0;
    const double yaw = 2.8 + 1.5 * m.t;  // crosses +pi at t = 0.23 s, then goes round again
    m.z(3) = wrap_pi(yaw);
    const Step& s = f.push(m);
    ASSERT_NE(s.kind, StepKind::kGated) << i;
    if (i > 20) worst = std::max(worst, std::abs(wrap_pi(f.positions(s.x)(3) - yaw)));
  }
  EXPECT_LT(worst, 1e-3);
  // From -pi side to +pi side: yaw going down through -pi.
  KalmanFilter g(o);
  for (int i = 0; i < 100; ++i) {
    m.t = i / 30.0;
    m.z(3) = wrap_pi(-2.9 - 1.0 * m.t);
    ASSERT_NE(g.push(m).kind, StepKind::kGated) << i;
  }
  EXPECT_NEAR(wrap_pi(g.positions(g.last().x)(3) - wrap_pi(-2.9 - 99 / 30.0)), 0.0, 1e-3);
}

TEST(KalmanCore, GapGrowsCovarianceAndLongGapRestarts) {
  Options o;
  o.max_gap_s = 0.5;
  KalmanFilter f(o);
  Measurement m = settle_at_constant_velocity(f);
  const double steady = f.position_covariance(f.last().p)(0, 0);
  m.t += 0.4;  // short gap: predicted over, the prior variance grows
  m.z(0) = 0.3 * m.t;
  const Step& s = f.push(m);
  ASSERT_EQ(s.kind, StepKind::kUpdate);
  EXPECT_GT(f.position_covariance(s.p_pred)(0, 0), 5.0 * steady);
  EXPECT_NEAR(f.positions(s.x_pred)(0), m.z(0), 0.01) << "the velocity carried over the gap";
  m.t += 0.6;  // long gap: restart on the pose
  m.z(0) = 5.0;
  const Step& r = f.push(m);
  EXPECT_EQ(r.kind, StepKind::kStart);
  EXPECT_DOUBLE_EQ(f.positions(r.x)(0), 5.0);
  EXPECT_DOUBLE_EQ(f.position_covariance(r.p)(0, 0), m.r(0, 0));
}

TEST(KalmanCore, SmootherBeatsFilterOnModelData) {
  Options o;
  o.process_sigma = {0.5, 0.5, 0.3, 0.4};
  const auto syn = simulate(o, some_r(), 600, 1.0 / 30.0, 11);
  KalmanFilter f(o);
  std::vector<Step> steps;
  double ef = 0.0, es = 0.0;
  for (const auto& m : syn.m) steps.push_back(f.push(m));
  std::vector<Eigen::VectorXd> xs;
  std::vector<Eigen::MatrixXd> ps;
  rts_smooth(steps, &xs, &ps);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    ef += (f.positions(steps[i].x) - syn.truth[i]).head<3>().squaredNorm();
    es += (f.positions(xs[i]) - syn.truth[i]).head<3>().squaredNorm();
  }
  EXPECT_LT(es, 0.8 * ef);
}

TEST(KalmanCore, DeterministicAndTimeOrderChecked) {
  Options o;
  const auto syn = simulate(o, some_r(), 300, 1.0 / 30.0, 5);
  std::vector<Eigen::VectorXd> a, b;
  for (auto* out : {&a, &b}) {
    KalmanFilter f(o);
    for (const auto& m : syn.m) out->push_back(f.push(m).x);
  }
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;  // bit-identical
  KalmanFilter f(o);
  f.push(syn.m[5]);
  EXPECT_THROW(f.push(syn.m[4]), std::invalid_argument);
}

TEST(KalmanCore, BadOptionsAreRefused) {
  Options o;
  o.process_sigma[2] = 0.0;
  EXPECT_THROW(KalmanFilter{o}, std::invalid_argument);
  o = Options();
  o.max_gap_s = -1.0;
  EXPECT_THROW(KalmanFilter{o}, std::invalid_argument);
}

TEST(KalmanCore, MeasurementNoiseFallsBackWithoutUsableCovariance) {
  NoiseOptions n;
  n.covariance_scale = 2.0;
  Matrix4 c = some_r();
  EXPECT_TRUE(measurement_noise(n, &c).isApprox(2.0 * c));
  const Matrix4 diag = n.sigma.array().square().matrix().asDiagonal();
  EXPECT_TRUE(measurement_noise(n, nullptr).isApprox(diag));
  c(2, 2) = -1.0;  // not positive definite
  EXPECT_TRUE(measurement_noise(n, &c).isApprox(diag));
  n.use_pose_covariance = false;
  c = some_r();
  EXPECT_TRUE(measurement_noise(n, &c).isApprox(diag));
}

TEST(KalmanCore, RecordRoundTrips) {
  RecordRow r;
  r.t = 1.25;
  r.valid = true;
  r.z = Vector4(0.1, -0.2, 1.3, 3.1);
  r.has_cov = true;
  r.cov = some_r();
  const std::string path = std::string(YOLOTAG_BINARY_DIR) + "/kalman_record_test.csv";
  {
    std::ofstream o(path);
    o << record_header() << "\n" << record_line(r) << "\n";
  }
  const auto rows = read_record(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].z, r.z);
  EXPECT_EQ(rows[0].cov, r.cov);
  {
    std::ofstream o(path);
    o << record_header() << "\n1,1,2\n";
  }
  try {
    read_record(path);
    FAIL() << "a short row must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
}
