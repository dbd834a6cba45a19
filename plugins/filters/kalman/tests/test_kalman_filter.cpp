// The `kalman` plugin loaded as users load it (test kit): the filter contract, gated poses
// reported with the prediction, gaps passed on, the pose covariance used as measurement noise,
// latency compensation, the smoother mode, the record file, and parameter errors.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "kalman_core.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

using yolotag::PluginKind;
using yolotag::PoseEstimate;
using yolotag::testkit::PluginHarness;

namespace {

PoseEstimate pose(double t, double x, double y = 0.0, double z = 1.0, double yaw = 0.0) {
  PoseEstimate p;
  p.t = t;
  p.valid = true;
  p.world_from_body.linear() = yolotag::rotation_from_rpy(0.01, -0.02, yaw);
  p.world_from_body.translation() = Eigen::Vector3d(x, y, z);
  p.marker_ids = {1};
  return p;
}

Eigen::Matrix<double, 6, 6> cov(double sxy, double sz, double syaw) {
  Eigen::Matrix<double, 6, 1> d;
  d << sxy * sxy, sxy * sxy, sz * sz, 1e-4, 1e-4, syaw * syaw;
  return d.asDiagonal();
}

// Pushes one by one; the test kit checks the causal contract (one out per push, same time).
std::vector<PoseEstimate> run_causal(const std::string& yaml, const std::vector<PoseEstimate>& in) {
  PluginHarness h(yaml, PluginKind::kFilter);
  std::vector<PoseEstimate> out = h.filter_causal(in);
  h.close();
  return out;
}

// A noisy 0.4 m/s line with occasional 20 cm z outliers.
std::vector<PoseEstimate> flight(int n, bool outliers, std::vector<double>* truth_z = nullptr) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  std::vector<PoseEstimate> in;
  for (int i = 0; i < n; ++i) {
    const double t = i / 30.0;
    double z = 1.0 + 0.1 * std::sin(t);
    if (truth_z) truth_z->push_back(z);
    auto p = pose(t, 0.4 * t + 0.003 * g(rng), 0.003 * g(rng), z + 0.01 * g(rng), 0.002 * g(rng));
    if (outliers && i > 40 && i % 50 == 0) {
      auto tr = p.world_from_body.translation();
      tr.z() += 0.2;
      p.world_from_body.translation() = tr;
    }
    p.covariance = cov(0.003, 0.01, 0.002);
    in.push_back(p);
  }
  return in;
}

}  // namespace

TEST(KalmanPlugin, CausalContractAndOwnCovariance) {
  const auto in = flight(200, false);
  const auto out = run_causal("plugin: kalman\n", in);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_TRUE(out[i].valid);
    ASSERT_TRUE(out[i].covariance.has_value());
    // The output's position variance is below the measurement's once the filter has history.
    if (i > 30) {
      EXPECT_LT((*out[i].covariance)(2, 2), (*in[i].covariance)(2, 2)) << i;
    }
    // Roll and pitch pass through.
    EXPECT_TRUE(out[i].world_from_body.linear().col(2).isApprox(in[i].world_from_body.linear().col(2), 1e-3));
  }
}

TEST(KalmanPlugin, GatedPoseIsReportedValidWithThePrediction) {
  std::vector<double> tz;
  const auto in = flight(300, true, &tz);
  const auto out = run_causal("plugin: kalman\nprocess_z: 0.3\ngate_chi2: 18.47\n", in);
  int gated = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const bool outlier = i > 40 && i % 50 == 0;
    if (outlier) {
      EXPECT_TRUE(out[i].valid);
      EXPECT_EQ(out[i].reason.rfind("gated (NIS ", 0), 0u) << out[i].reason;
      EXPECT_LT(std::abs(out[i].xyz_yaw().z - tz[i]), 0.03) << i;
    }
    if (out[i].reason.find("gated") != std::string::npos) ++gated;
  }
  EXPECT_EQ(gated, 5);
}

TEST(KalmanPlugin, InvalidPosesPassThroughAndLongGapRestarts) {
  auto in = flight(120, false);
  for (int i = 50; i < 60; ++i) in[i] = PoseEstimate::invalid(in[i].t, "no detections");
  for (int i = 60; i < 120; ++i) in[i].t += 1.0;  // 1.33 s without a pose: restart
  const auto out = run_causal("plugin: kalman\n", in);
  for (int i = 50; i < 60; ++i) {
    EXPECT_FALSE(out[i].valid);
    EXPECT_EQ(out[i].reason, "no detections");
  }
  // The first pose after the long gap is the measurement itself (a restart).
  EXPECT_NEAR(out[60].xyz_yaw().x, in[60].xyz_yaw().x, 1e-12);
}

TEST(KalmanPlugin, PoseCovarianceWeighsTheMeasurements) {
  // Two poses disagree by 10 cm in z; the one with the 10x larger z sigma barely counts.
  auto a = flight(60, false);
  auto b = a;
  auto last = a.back();
  auto tr = last.world_from_body.translation();
  tr.z() += 0.05;
  last.world_from_body.translation() = tr;
  a.back() = last;
  a.back().covariance = cov(0.003, 0.1, 0.002);
  b.back() = last;
  const std::string y = "plugin: kalman\ngate_chi2: 0\n";
  const double za = run_causal(y, a).back().xyz_yaw().z;
  const double zb = run_causal(y, b).back().xyz_yaw().z;
  const double z0 = run_causal(y, flight(60, false)).back().xyz_yaw().z;  // unmoved last pose
  EXPECT_LT(std::abs(za - z0), 0.2 * std::abs(zb - z0));
  // Without the covariance (use_pose_covariance false) both weigh the same.
  const std::string y2 = y + "use_pose_covariance: false\n";
  EXPECT_DOUBLE_EQ(run_causal(y2, a).back().xyz_yaw().z, run_causal(y2, b).back().xyz_yaw().z);
}

TEST(KalmanPlugin, PredictMsExtrapolatesAlongTheVelocity) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 200; ++i) {
    auto p = pose(i / 30.0, 0.4 * i / 30.0, 0.0, 1.0, 0.1);
    p.covariance = cov(0.003, 0.01, 0.002);
    in.push_back(p);
  }
  const auto now = run_causal("plugin: kalman\n", in);
  const auto ahead = run_causal("plugin: kalman\npredict_ms: 50\n", in);
  EXPECT_NEAR(now.back().xyz_yaw().x, 0.4 * 199 / 30.0, 1e-4);
  EXPECT_NEAR(ahead.back().xyz_yaw().x - now.back().xyz_yaw().x, 0.4 * 0.05, 1e-4);
  EXPECT_GT((*ahead.back().covariance)(0, 0), (*now.back().covariance)(0, 0));
}

TEST(KalmanPlugin, SmootherHoldsEverythingAndIsCloserToTheTruth) {
  std::vector<double> tz;
  auto in = flight(400, false, &tz);
  in[100] = PoseEstimate::invalid(in[100].t, "no detections");
  PluginHarness h("plugin: kalman\nmode: smoother\n", PluginKind::kFilter);
  auto& f = dynamic_cast<yolotag::Filter&>(h.stage());
  for (const auto& p : in) EXPECT_TRUE(f.push(p).empty());
  const auto out = f.flush();
  ASSERT_EQ(out.size(), in.size());
  EXPECT_FALSE(out[100].valid);
  const auto causal = run_causal("plugin: kalman\n", in);
  double es = 0.0, ec = 0.0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].t, in[i].t);
    if (!out[i].valid) continue;
    es += std::pow(out[i].xyz_yaw().z - tz[i], 2);
    ec += std::pow(causal[i].xyz_yaw().z - tz[i], 2);
  }
  EXPECT_LT(es, 0.8 * ec);
}

TEST(KalmanPlugin, YawWrapsInTheOutput) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 120; ++i) {
    auto p = pose(i / 30.0, 0.0, 0.0, 1.0, yolotag::wrap_angle(3.0 + 1.0 * i / 30.0));
    p.covariance = cov(0.003, 0.01, 0.002);
    in.push_back(p);
  }
  const auto out = run_causal("plugin: kalman\n", in);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double y = out[i].xyz_yaw().yaw;
    EXPECT_LE(std::abs(y), M_PI);
    EXPECT_LT(std::abs(yolotag::wrap_angle(y - in[i].xyz_yaw().yaw)), 0.01) << i;
  }
}

TEST(KalmanPlugin, DeterministicRuns) {
  const auto in = flight(300, true);
  const auto a = run_causal("plugin: kalman\nmodel: constant_acceleration\nprocess_xy: 2\n", in);
  const auto b = run_causal("plugin: kalman\nmodel: constant_acceleration\nprocess_xy: 2\n", in);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].world_from_body.matrix() == b[i].world_from_body.matrix()) << i;
    ASSERT_EQ(a[i].reason, b[i].reason);
  }
}

TEST(KalmanPlugin, RecordPathWritesTheRawInputs) {
  const auto in = flight(50, false);
  const std::string path = std::string(YOLOTAG_BINARY_DIR) + "/kalman_plugin_record.csv";
  run_causal("plugin: kalman\nrecord_path: " + path + "\n", in);
  const auto rows = yolotag::kalman::read_record(path);
  ASSERT_EQ(rows.size(), in.size());
  EXPECT_TRUE(rows[10].has_cov);
  EXPECT_DOUBLE_EQ(rows[10].z(0), in[10].xyz_yaw().x);
  EXPECT_DOUBLE_EQ(rows[10].cov(2, 2), (*in[10].covariance)(2, 2));
}

TEST(KalmanPlugin, BadParametersNameTheKey) {
  auto expect_error = [](const std::string& yaml, const std::string& key) {
    try {
      PluginHarness h(yaml, PluginKind::kFilter);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const yolotag::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_error("plugin: kalman\nmode: smoother\npredict_ms: 30\n", "predict_ms");
  expect_error("plugin: kalman\ngate_chi2: 0.5\n", "gate_chi2");
  expect_error("plugin: kalman\nmodel: constant_jerk\n", "model");
  expect_error("plugin: kalman\nprocess_z: -1\n", "process_z");
}
