// Umeyama alignment recovers known transforms and never reflects.

#include <gtest/gtest.h>

#include <random>

#include "test_util.hpp"
#include "yolotag_eval/alignment.hpp"
#include "yolotag_eval/errors.hpp"

using namespace yolotag::eval;

namespace {

std::vector<Eigen::Vector3d> random_points(std::size_t n, unsigned seed, double z_spread = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), z = u(rng) * z_spread;
    p.emplace_back(x, y, z);
  }
  return p;
}

std::vector<Eigen::Vector3d> transform(const std::vector<Eigen::Vector3d>& p, const Eigen::Matrix3d& r,
                                       const Eigen::Vector3d& t, double s) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& q : p) out.push_back(s * r * q + t);
  return out;
}

Eigen::Matrix3d rot(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

// gt = s R est + t: the fit must return exactly that transform.
TEST(Alignment, Se3RecoversRotationAndTranslation) {
  const auto est = random_points(50, 1);
  const Eigen::Matrix3d r = rot(0.3, -0.2, 1.1);
  const Eigen::Vector3d t(0.5, -1.0, 2.0);
  const Alignment a = fit_alignment(est, transform(est, r, t, 1.0), AlignMode::kSe3);
  EXPECT_LT((a.rotation - r).norm(), 1e-10);
  EXPECT_LT((a.translation - t).norm(), 1e-10);
  EXPECT_DOUBLE_EQ(a.scale, 1.0);
}

TEST(Alignment, Sim3RecoversScale) {
  const auto est = random_points(40, 2);
  const Eigen::Matrix3d r = rot(-0.4, 0.1, -2.5);
  const Eigen::Vector3d t(3.0, 0.2, -0.7);
  const Alignment a = fit_alignment(est, transform(est, r, t, 1.7), AlignMode::kSim3);
  EXPECT_NEAR(a.scale, 1.7, 1e-10);
  EXPECT_LT((a.rotation - r).norm(), 1e-10);
  EXPECT_LT((a.translation - t).norm(), 1e-10);
  EXPECT_LT((a.apply(est[3]) - (1.7 * r * est[3] + t)).norm(), 1e-10);
}

TEST(Alignment, Se2RecoversYawAndOffsetsOnly) {
  const auto est = random_points(30, 3);
  const Eigen::Matrix3d r = rot(0, 0, 0.8);
  const Eigen::Vector3d t(1.0, -2.0, 0.3);
  const Alignment a = fit_alignment(est, transform(est, r, t, 1.0), AlignMode::kSe2);
  EXPECT_NEAR(a.yaw(), 0.8, 1e-10);
  EXPECT_LT((a.rotation - r).norm(), 1e-10);
  EXPECT_LT((a.translation - t).norm(), 1e-10);
  EXPECT_NEAR(a.apply_yaw(0.5), 1.3, 1e-12);
}

TEST(Alignment, Se2DoesNotTiltEvenWhenTheDataIsTilted) {
  // Truth tilted by 10 degrees of roll: se2 cannot represent it and must stay a rotation
  // about z (z axis kept), where se3 recovers the tilt.
  const auto est = random_points(60, 4);
  const Eigen::Matrix3d r = rot(0.17, 0, 0.4);
  const auto gt = transform(est, r, Eigen::Vector3d(0.1, 0.2, 0.3), 1.0);
  const Alignment a2 = fit_alignment(est, gt, AlignMode::kSe2);
  EXPECT_LT((a2.rotation.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(a2.rotation.determinant(), 1.0, 1e-12);
  const Alignment a3 = fit_alignment(est, gt, AlignMode::kSe3);
  EXPECT_LT((a3.rotation - r).norm(), 1e-10);
}

TEST(Alignment, NoReflectionForMirroredData) {
  // GT is the mirror image (x -> -x) of EST: the best proper rotation is not the mirror.
  const auto est = random_points(40, 5);
  std::vector<Eigen::Vector3d> gt;
  for (const auto& p : est) gt.emplace_back(-p.x(), p.y(), p.z());
  for (AlignMode m : {AlignMode::kSe2, AlignMode::kSe3, AlignMode::kSim3}) {
    const Alignment a = fit_alignment(est, gt, m);
    EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12) << to_string(m);
    EXPECT_GT(a.scale, 0.0);
  }
}

TEST(Alignment, NoisyDataAlignsCloseToTheTruth) {
  const Trajectory traj = synth::eight(900, 0.0, 0.02, 7);
  const auto est = traj.valid_positions();
  const Eigen::Matrix3d r = rot(0, 0, -0.35);
  const Eigen::Vector3d t(0.4, 0.1, -0.05);
  std::vector<Eigen::Vector3d> clean;
  const Trajectory truth = synth::eight(900);
  for (const auto& p : truth.valid_positions()) clean.push_back(r * p + t);
  const Alignment a = fit_alignment(est, clean, AlignMode::kSe2);
  EXPECT_NEAR(a.yaw(), -0.35, 2e-3);
  EXPECT_LT((a.translation - t).norm(), 0.01);
}

TEST(Alignment, NoneIsIdentity) {
  const auto est = random_points(5, 6);
  const Alignment a = fit_alignment(est, est, AlignMode::kNone);
  EXPECT_EQ(a.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(a.translation, Eigen::Vector3d::Zero());
}

TEST(Alignment, BadInputs) {
  const auto p = random_points(5, 8);
  const std::vector<Eigen::Vector3d> two(p.begin(), p.begin() + 2);
  EXPECT_THROW(fit_alignment(p, two, AlignMode::kSe3), EvalError);  // mismatched lengths
  EXPECT_THROW(fit_alignment(two, two, AlignMode::kSe3), EvalError);
  EXPECT_NO_THROW(fit_alignment(two, two, AlignMode::kSe2));
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(fit_alignment(same, same, AlignMode::kSim3), EvalError);
  EXPECT_THROW(parse_align_mode("se4"), EvalError);
  EXPECT_EQ(parse_align_mode("sim3"), AlignMode::kSim3);
}
