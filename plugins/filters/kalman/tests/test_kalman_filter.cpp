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
#include "yolotag/commanded_acceleration.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/make_stage.hpp"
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
    // Last argument's noise first: the order gcc gave the draws as one call's arguments (C++
    // leaves it open), so that clang draws the same.
    const double n_yaw = g(rng), n_z = g(rng), n_y = g(rng), n_x = g(rng);
    auto p = pose(t, 0.4 * t + 0.003 * n_x, 0.003 * n_y, z + 0.01 * n_z, 0.002 * n_yaw);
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

// --- Optional inputs: the controller's commanded acceleration, the telemetry velocity. ---

namespace {

// x = A sin(w t): a manoeuvre the low process noise of the closed-loop pipelines lags behind.
constexpr double kA = 0.5, kW = 3.0;
double truth_x(double t, double a = kA, double w = kW) { return a * std::sin(w * t); }
double truth_vx(double t, double a = kA, double w = kW) { return a * w * std::cos(w * t); }

std::vector<PoseEstimate> sine_flight(int n, double sigma, double a = kA, double w = kW) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  std::vector<PoseEstimate> in;
  for (int i = 0; i < n; ++i) {
    const double t = i / 30.0;
    // z's noise first: the order gcc gave the draws as one call's arguments (see above).
    const double n_z = g(rng), n_y = g(rng), n_x = g(rng);
    auto p = pose(t, truth_x(t, a, w) + sigma * n_x, 2.0 + sigma * n_y, 1.0 + sigma * n_z, 0.0);
    p.covariance = cov(sigma, sigma, 0.002);
    in.push_back(p);
  }
  return in;
}

double rms_x_error(const std::vector<PoseEstimate>& out, std::size_t skip) {
  double se = 0.0;
  for (std::size_t i = skip; i < out.size(); ++i) {
    const double e = out[i].world_from_body.translation().x() - truth_x(out[i].t);
    se += e * e;
  }
  return std::sqrt(se / static_cast<double>(out.size() - skip));
}

const std::string kSlow = "plugin: kalman\nprocess_xy: 0.05\n";

}  // namespace

TEST(KalmanPlugin, CommandedAccelerationWithoutAControllerIsAConfigError) {
  try {
    PluginHarness h(kSlow + "control_input: commanded_acceleration\n", PluginKind::kFilter);
    FAIL() << "configured without a controller";
  } catch (const yolotag::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("control_input"), std::string::npos) << what;
    EXPECT_NE(what.find("controller sink"), std::string::npos) << what;
  }
  auto store = std::make_shared<yolotag::SharedObjectStore>();
  store->view_for("sinks.0", nullptr)
      ->get_or_create<yolotag::CommandedAccelerationChannel>(yolotag::kCommandedAccelerationChannelName, [] {
        return std::make_unique<yolotag::CommandedAccelerationChannel>();
      });
  yolotag::testkit::HarnessOptions o;
  o.shared = store;
  for (const std::string bad : {"model: constant_acceleration\n", "mode: smoother\n"}) {
    EXPECT_THROW(PluginHarness(kSlow + "control_input: commanded_acceleration\n" + bad, PluginKind::kFilter, o),
                 yolotag::ConfigError)
        << bad;
  }
}

TEST(KalmanPlugin, CommandedAccelerationRemovesTheLag) {
  // The channel a controller sink would make, filled in advance with the acceleration of every
  // frame interval (frame j's value is flown over the interval before frame j + delay).
  const int n = 300, delay = 7;
  const auto in = sine_flight(n, 0.003);
  auto run = [&](bool with_input) {
    auto store = std::make_shared<yolotag::SharedObjectStore>();
    auto channel = store->view_for("sinks.0", nullptr)
                       ->get_or_create<yolotag::CommandedAccelerationChannel>(
                           yolotag::kCommandedAccelerationChannelName,
                           [] { return std::make_unique<yolotag::CommandedAccelerationChannel>(); });
    for (int j = 0; j < n; ++j) {
      yolotag::CommandedAcceleration a;
      const int i = j + delay;  // the interval (t_{i-1}, t_i]: its mean acceleration
      a.world.x() = (truth_vx(i / 30.0) - truth_vx((i - 1) / 30.0)) * 30.0;
      a.horizontal_valid = true;
      channel->publish(static_cast<std::uint64_t>(j), a);
    }
    yolotag::testkit::HarnessOptions o;
    o.shared = store;
    PluginHarness h(kSlow + (with_input ? "control_input: commanded_acceleration\ncontrol_delay_frames: 7\n" : ""),
                    PluginKind::kFilter, o);
    auto out = h.filter_causal(in);  // push(): the run index is the count of pushes
    h.close();
    return out;
  };
  const auto with = run(true), without = run(false);
  const double e_with = rms_x_error(with, 30), e_without = rms_x_error(without, 30);
  EXPECT_LT(e_with, 0.4 * e_without) << "with " << e_with << " m, without " << e_without << " m";
  EXPECT_LT(e_with, 0.004);
  // Deterministic.
  const auto again = run(true);
  for (std::size_t i = 0; i < with.size(); ++i)
    ASSERT_EQ(again[i].world_from_body.matrix(), with[i].world_from_body.matrix()) << i;
}

namespace {

// Telemetry of a vehicle whose yaw reference ("north") is not the map's x: the map yaw of the
// body is 90 deg (facing +y), the vehicle reports 30 deg (clockwise from its north).
constexpr double kDeg = M_PI / 180.0;
constexpr double kMapYaw = 90.0 * kDeg, kNedYaw = 30.0 * kDeg;
// A slow manoeuvre (0.2 m/s, 0.1 m/s^2) with 2 cm poses: what a far-away, few-marker view gives.
constexpr double kSlowA = 0.4, kSlowW = 0.5;

yolotag::VehicleTelemetry telemetry_of(const Eigen::Vector3d& v_world, int report) {
  // world = Rz(map + ned) (n, -e, -d)  =>  (n, -e) = Rz(-(map + ned)) world.
  const double c = std::cos(kMapYaw + kNedYaw), s = std::sin(kMapYaw + kNedYaw);
  const double n = c * v_world.x() + s * v_world.y(), w = -s * v_world.x() + c * v_world.y();
  yolotag::VehicleTelemetry tm;
  tm.velocity_ned = Eigen::Vector3d(n, -w, -v_world.z());
  tm.yaw = kNedYaw;
  tm.received = std::chrono::steady_clock::time_point(std::chrono::milliseconds(200 * report));
  return tm;
}

// A 5 Hz report at every 6th frame of a 30 Hz flight, or (repeat) on every frame until the next.
std::vector<PoseEstimate> with_telemetry(const std::string& yaml, const std::vector<PoseEstimate>& in,
                                         bool telemetry, bool repeat) {
  PluginHarness h(yaml, PluginKind::kFilter);
  auto& f = dynamic_cast<yolotag::Filter&>(h.stage());
  std::vector<PoseEstimate> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const int report = static_cast<int>(i / 6);
    const double tr = report * 6 / 30.0;
    const auto tm = telemetry_of(Eigen::Vector3d(truth_vx(tr, kSlowA, kSlowW), 0.0, 0.0), report);
    // No report on the first frames: the filter starts there and uses none.
    const bool has = telemetry && report >= 1 && (repeat || i % 6 == 0);
    const yolotag::FilterInput input{in[i], i, has ? &tm : nullptr, false, std::nullopt};
    auto got = f.push_input(input);
    EXPECT_EQ(got.size(), 1u);
    out.push_back(got[0]);
  }
  h.close();
  return out;
}

}  // namespace

TEST(KalmanPlugin, TelemetryVelocityInTheVehiclesOwnNedFrame) {
  std::vector<PoseEstimate> in = sine_flight(300, 0.02, kSlowA, kSlowW);
  for (auto& p : in) p.world_from_body.linear() = yolotag::rotation_from_rpy(0.0, 0.0, kMapYaw);
  const std::string yaml =
      "plugin: kalman\nprocess_xy: 0.2\nprocess_z: 0.2\nuse_telemetry_velocity: true\n"
      "telemetry_velocity_sigma: 0.02\n";
  const auto with = with_telemetry(yaml, in, true, false);
  const auto without = with_telemetry(yaml, in, false, false);
  auto velocity_rmse = [](const std::vector<PoseEstimate>& out) {
    double se = 0.0;
    for (std::size_t i = 30; i < out.size(); ++i) {
      const Eigen::Vector3d truth(truth_vx(out[i].t, kSlowA, kSlowW), 0.0, 0.0);
      se += (out[i].velocity->head<3>() - truth).squaredNorm();
    }
    return std::sqrt(se / static_cast<double>(out.size() - 30));
  };
  const double e_with = velocity_rmse(with), e_without = velocity_rmse(without);
  // A wrong rotation (a sign, the NED z) would put the 1.5 m/s swings on the wrong axis.
  EXPECT_LT(e_with, 0.6 * e_without) << "with " << e_with << " m/s, without " << e_without << " m/s";
  EXPECT_LT(e_with, 0.03);
  // One report is used once: repeating it on the frames until the next changes nothing.
  const auto repeated = with_telemetry(yaml, in, true, true);
  for (std::size_t i = 0; i < with.size(); ++i)
    ASSERT_EQ(repeated[i].world_from_body.matrix(), with[i].world_from_body.matrix()) << i;
  // Off by default.
  const auto off = with_telemetry("plugin: kalman\nprocess_xy: 0.2\nprocess_z: 0.2\n", in, true, false);
  for (std::size_t i = 0; i < off.size(); ++i)
    ASSERT_EQ(off[i].world_from_body.matrix(), without[i].world_from_body.matrix()) << i;
}
