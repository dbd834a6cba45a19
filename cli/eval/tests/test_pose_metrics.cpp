// ATE statistics, wrapped yaw errors and RPE on hand-worked cases.

#include <gtest/gtest.h>

#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/pose_metrics.hpp"

using namespace yolotag::eval;

TEST(ErrorStats, HandWorked) {
  // |e| = 3, 4, 0, 5 -> rmse sqrt((9+16+0+25)/4) = sqrt(12.5), mean 3, median (3+4)/2, max 5.
  const ErrorStats s = error_stats({3, -4, 0, 5});
  EXPECT_EQ(s.n, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 3.5);
  EXPECT_DOUBLE_EQ(s.max, 5.0);
  EXPECT_DOUBLE_EQ(error_stats({2, 9, 1}).median, 2.0);
  EXPECT_TRUE(std::isnan(error_stats({}).rmse));
}

TEST(PositionErrors, TwoAndThreeDimensions) {
  const std::vector<Eigen::Vector3d> est{{3, 4, 12}, {0, 0, 0}}, gt{{0, 0, 0}, {0, 0, 1}};
  const auto e3 = position_errors(est, gt, 3), e2 = position_errors(est, gt, 2);
  EXPECT_DOUBLE_EQ(e3[0], 13.0);
  EXPECT_DOUBLE_EQ(e2[0], 5.0);
  EXPECT_DOUBLE_EQ(e3[1], 1.0);
  EXPECT_DOUBLE_EQ(e2[1], 0.0);
  EXPECT_THROW(position_errors(est, {gt[0]}, 3), EvalError);
}

TEST(YawErrors, WrapAcrossPi) {
  const double d = M_PI / 180;
  const auto e = yaw_errors({179 * d, -179 * d, 10 * d, M_PI}, {-179 * d, 179 * d, 350 * d, -M_PI});
  EXPECT_NEAR(e[0], -2 * d, 1e-12);
  EXPECT_NEAR(e[1], 2 * d, 1e-12);
  EXPECT_NEAR(e[2], 20 * d, 1e-12);
  EXPECT_NEAR(e[3], 0.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-15);  // the range is (-pi, pi]
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_THROW(yaw_errors({0}, {}), EvalError);
}

namespace {
PairedSamples straight_line(double est_speed, double gt_speed, double est_yaw, double gt_yaw) {
  PairedSamples p;
  for (int i = 0; i <= 40; ++i) {
    const double t = 0.1 * i;
    p.t.push_back(t);
    p.gt.emplace_back(gt_speed * t, 0, 1);
    p.est.emplace_back(est_speed * t + 5.0, 0, 1);  // a constant offset: RPE ignores it
    p.gt_yaw.push_back(gt_yaw);
    p.est_yaw.push_back(est_yaw);
    p.gt_index.push_back(static_cast<std::size_t>(i));
  }
  return p;
}
}  // namespace

TEST(Rpe, SpeedErrorOverOneSecond) {
  // 41 pairs at 10 Hz over 4 s; i pairs with i + 10 (t + 1 s): EST flies at 1.2
  // m/s, GT at 1.0: 31 steps, each 0.2 m off; the constant 5-m offset does not count.
  const RpeResult r = relative_pose_error(straight_line(1.2, 1.0, 0.0, 0.0), 1.0);
  EXPECT_EQ(r.trans.n, 31u);
  EXPECT_NEAR(r.trans.rmse, 0.2, 1e-9);
  EXPECT_NEAR(r.yaw_deg.rmse, 0.0, 1e-12);
}

TEST(Rpe, StepsAreComparedInEachOwnHeadingFrame) {
  // Both fly +x; EST believes it faces 90 deg left, GT faces +x. In its own heading frame
  // EST moved 1 m to its right (-y), GT 1 m forward: |(0,-1) - (1,0)| = sqrt(2). A constant
  // heading offset costs no yaw RPE.
  const RpeResult r = relative_pose_error(straight_line(1.0, 1.0, M_PI / 2, 0.0), 1.0);
  EXPECT_NEAR(r.trans.rmse, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.yaw_deg.rmse, 0.0, 1e-12);
}

TEST(Rpe, GapsAreSkippedAndTimeIsRequired) {
  PairedSamples p = straight_line(1.2, 1.0, 0, 0);
  // Drop pairs 11..29 (t 1.1 .. 2.9): starts 0..10 would have to jump the gap (> 1.5 s).
  for (auto* v : {&p.t}) v->erase(v->begin() + 11, v->begin() + 30);
  p.gt.erase(p.gt.begin() + 11, p.gt.begin() + 30);
  p.est.erase(p.est.begin() + 11, p.est.begin() + 30);
  p.gt_yaw.erase(p.gt_yaw.begin() + 11, p.gt_yaw.begin() + 30);
  p.est_yaw.erase(p.est_yaw.begin() + 11, p.est_yaw.begin() + 30);
  p.gt_index.erase(p.gt_index.begin() + 11, p.gt_index.begin() + 30);
  const RpeResult r = relative_pose_error(p, 1.0);
  // Left: t 0..1.0 (11 pairs) and 3.0..4.0 (11 pairs). Within-segment 1-s steps: 0->1.0
  // and 3.0->4.0; any start between 0.1 and 1.0 would land at >= 3.0 (a gap).
  EXPECT_EQ(r.trans.n, 2u);
  EXPECT_NEAR(r.trans.rmse, 0.2, 1e-9);
  PairedSamples untimed = p;
  for (double& t : untimed.t) t = kNaN;
  EXPECT_THROW(relative_pose_error(untimed, 1.0), EvalError);
}
