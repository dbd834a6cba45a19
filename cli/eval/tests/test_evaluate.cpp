// The whole evaluation on synthetic flights: known errors come out as known numbers.

#include <gtest/gtest.h>

#include "test_util.hpp"
#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/evaluate.hpp"
#include "yolotag_eval/trajectory_io.hpp"

using namespace yolotag::eval;

namespace {
// EST = R_z(yaw) GT + t, and every k-th frame without a pose.
Trajectory transformed(const Trajectory& gt, double yaw, const Eigen::Vector3d& t, std::size_t drop_every = 0) {
  Trajectory est = gt;
  est.name = "est";
  est.has_valid_column = drop_every > 0;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (std::size_t i = 0; i < est.samples.size(); ++i) {
    auto& s = est.samples[i];
    s.position = r * s.position + t;
    s.yaw = wrap_angle(s.yaw + yaw);
    if (drop_every > 0 && i % drop_every == 0) s.valid = false;
  }
  return est;
}
}  // namespace

TEST(Evaluate, ConstantOffsetWithoutAlignment) {
  const Trajectory gt = synth::eight(600);
  const Trajectory est = transformed(gt, 0.0, {0.3, 0.4, 0.12}, 4);  // 150 of 600 frames lost
  const EvalResult r = evaluate(est, gt, {});
  EXPECT_EQ(r.n_est, 600u);
  EXPECT_EQ(r.n_est_valid, 450u);
  EXPECT_EQ(r.n_pairs, 450u);  // invalid rows are out of every pose metric
  EXPECT_DOUBLE_EQ(r.availability, 0.75);
  EXPECT_NEAR(r.ate_2d.rmse, 0.5, 1e-12);
  EXPECT_NEAR(r.ate_3d.rmse, std::sqrt(0.2644), 1e-12);  // sqrt(0.3^2 + 0.4^2 + 0.12^2)
  EXPECT_NEAR(r.ate_3d.max, std::sqrt(0.2644), 1e-12);
  EXPECT_NEAR(r.yaw_deg.rmse, 0.0, 1e-9);
  ASSERT_TRUE(r.rpe.has_value());
  EXPECT_NEAR(r.rpe->trans.rmse, 0.0, 1e-9);  // a constant offset moves no step
  // Curve distances use the whole sequences: GT samples whose EST frame was lost are
  // farther from EST than 0.5 m by up to the path between two samples (< 0.05 m here).
  EXPECT_LE(r.hausdorff_2d, 0.55);
  EXPECT_LE(r.frechet_2d, 0.55);
  EXPECT_GE(r.frechet_2d, r.hausdorff_2d);  // every point is coupled with some point
  EXPECT_GE(r.frechet_3d, r.hausdorff_3d);
  // Without lost frames the index coupling bounds the Fréchet distance by the offset.
  const EvalResult full = evaluate(transformed(gt, 0.0, {0.3, 0.4, 0.12}), gt, {});
  EXPECT_LE(full.frechet_2d, 0.5 + 1e-12);
  EXPECT_LE(full.frechet_3d, std::sqrt(0.2644) + 1e-12);
  EXPECT_GT(full.hausdorff_2d, 0.2);
  EXPECT_DOUBLE_EQ(full.availability, 1.0);
}

TEST(Evaluate, Se2AlignmentRemovesARigidError) {
  const Trajectory gt = synth::eight(900);
  const Trajectory est = transformed(gt, 0.3, {1.0, -0.5, 0.2});
  const EvalResult none = evaluate(est, gt, {});
  EXPECT_GT(none.ate_3d.rmse, 0.3);
  EXPECT_NEAR(none.yaw_deg.rmse, 0.3 * 180 / M_PI, 1e-9);
  EvalOptions o;
  o.align = AlignMode::kSe2;
  const EvalResult r = evaluate(est, gt, o);
  EXPECT_NEAR(r.alignment.yaw(), -0.3, 1e-9);
  EXPECT_LT(r.ate_3d.rmse, 1e-9);
  EXPECT_LT(r.yaw_deg.rmse, 1e-7);
  EXPECT_LT(r.hausdorff_3d, 1e-9);
  EXPECT_LT(r.frechet_3d, 1e-9);
}

TEST(Evaluate, Sim3RecoversScaleDrift) {
  const Trajectory gt = synth::eight(300);
  Trajectory est = gt;
  for (auto& s : est.samples) s.position *= 0.8;
  EvalOptions o;
  o.align = AlignMode::kSim3;
  const EvalResult r = evaluate(est, gt, o);
  EXPECT_NEAR(r.alignment.scale, 1.25, 1e-9);
  EXPECT_LT(r.ate_3d.rmse, 1e-9);
}

TEST(Evaluate, NoisyEstimateGivesTheNoiseLevel) {
  // Independent N(0, 0.02 m) per axis: ATE RMSE 3-D ~ 0.02 sqrt(3) = 0.0346.
  const Trajectory gt = synth::eight(3000);
  Trajectory est = synth::eight(3000, 0.0, 0.02, 11);
  const EvalResult r = evaluate(est, gt, {});
  EXPECT_NEAR(r.ate_3d.rmse, 0.02 * std::sqrt(3.0), 0.002);
  EXPECT_NEAR(r.ate_2d.rmse, 0.02 * std::sqrt(2.0), 0.002);
  EXPECT_GT(r.hausdorff_3d, r.ate_3d.rmse);  // the worst point, not the typical one
}

TEST(Evaluate, IndexPairingForLogsWithoutTimestamps) {
  // EST sampled at 3x GT's rate over the same flight, without timestamps.
  const Trajectory gt = synth::eight(200);
  Trajectory dense = synth::eight(598);  // (598 - 1) = 3 (200 - 1): every 3rd sample on GT's
  for (auto& s : dense.samples) s.t = kNaN;
  dense.has_time = false;
  EvalOptions o;
  o.pairing.mode = Pairing::kIndex;
  const EvalResult r = evaluate(dense, gt, o);
  EXPECT_EQ(r.n_pairs, 200u);
  EXPECT_LT(r.ate_3d.rmse, 1e-9);
  ASSERT_TRUE(r.rpe.has_value());  // pairs carry GT's time
  EXPECT_THROW(evaluate(dense, gt, {}), EvalError);  // time pairing needs time
}

TEST(Evaluate, SinkCsvWithGroundTruthColumnsEndToEnd) {
  std::string csv = "frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px,gt_x,gt_y,gt_z,gt_yaw\n";
  char buf[256];
  for (int i = 0; i < 90; ++i) {
    const double t = i / 30.0;
    const bool valid = i % 10 != 5;
    const double gx = 1.0 + 0.5 * t, gy = 2.0, gz = 1.0, gyaw = 1.5;
    if (valid)
      std::snprintf(buf, sizeof buf, "%d,%.6f,1,%.6f,%.6f,%.6f,%.6f,,,,,3,0.5,%.6f,%.6f,%.6f,%.6f\n", i, t, gx + 0.03,
                    gy - 0.04, gz, gyaw + 0.01, gx, gy, gz, gyaw);
    else
      std::snprintf(buf, sizeof buf, "%d,%.6f,0,,,,,,,,,0,,%.6f,%.6f,%.6f,%.6f\n", i, t, gx, gy, gz, gyaw);
    csv += buf;
  }
  // Quaternion columns present but empty on valid rows is an error ...
  EXPECT_THROW(parse_trajectory(csv, "run.csv"), InputError);
  // ... so write the sink's format without them.
  std::string plain;
  for (std::size_t pos = 0; pos < csv.size();) {
    std::size_t nl = csv.find('\n', pos);
    std::string line = csv.substr(pos, nl - pos);
    pos = nl + 1;
    std::string out;
    int field = 0;
    for (std::size_t k = 0, start = 0; k <= line.size(); ++k)
      if (k == line.size() || line[k] == ',') {
        if (field < 7 || field > 10) out += (out.empty() ? "" : ",") + line.substr(start, k - start);
        ++field;
        start = k + 1;
      }
    plain += out + "\n";
  }
  const LoadedTrajectory lt = parse_trajectory(plain, "run.csv");
  ASSERT_TRUE(lt.ground_truth.has_value());
  const EvalResult r = evaluate(lt.estimate, *lt.ground_truth, {});
  EXPECT_EQ(r.n_est, 90u);
  EXPECT_EQ(r.n_est_valid, 81u);
  EXPECT_NEAR(r.availability, 0.9, 1e-12);
  EXPECT_NEAR(r.ate_2d.rmse, 0.05, 1e-6);
  EXPECT_NEAR(r.yaw_deg.rmse, 0.01 * 180 / M_PI, 1e-4);
  const std::string json = r.to_json();
  for (const char* key : {"\"ate_rmse_2d\"", "\"ate_rmse_3d\"", "\"hausdorff_2d\"", "\"hausdorff_3d\"",
                          "\"frechet_2d\"", "\"frechet_3d\"", "\"yaw_rmse_deg\"", "\"availability\"",
                          "\"n_est\"", "\"n_gt\"", "\"rpe_trans_rmse\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(Evaluate, NothingToScore) {
  const Trajectory gt = synth::eight(10);
  Trajectory est = gt;
  for (auto& s : est.samples) s.valid = false;
  EXPECT_THROW(evaluate(est, gt, {}), EvalError);
}
