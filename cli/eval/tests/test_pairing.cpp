// Time and index pairing, checked against hand-worked cases.

#include <gtest/gtest.h>

#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/pairing.hpp"

using namespace yolotag::eval;

namespace {
Trajectory line(const std::string& name, std::vector<double> t, std::vector<double> x,
                std::vector<double> yaw = {}) {
  std::vector<Eigen::Vector3d> p;
  for (double v : x) p.emplace_back(v, 0.0, 0.0);
  return make_trajectory(name, t, p, yaw);
}
}  // namespace

TEST(TimePairing, NearestWithinToleranceAndEachGtOnce) {
  // GT at 0, 0.1, 0.2, 0.3; EST at 0.004 (-> 0), 0.095 (-> 0.1), 0.097 (-> 0.1, closer:
  // replaces 0.095), 0.25 (0.05 from both: unpaired at 0.01 tolerance).
  const Trajectory gt = line("gt", {0.0, 0.1, 0.2, 0.3}, {0, 1, 2, 3});
  const Trajectory est = line("est", {0.004, 0.095, 0.097, 0.25}, {10, 11, 12, 13});
  const PairedSamples p = pair_samples(est, gt, {Pairing::kTime, 0.01});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.gt_index[0], 0u);
  EXPECT_DOUBLE_EQ(p.est[0].x(), 10.0);
  EXPECT_EQ(p.gt_index[1], 1u);
  EXPECT_DOUBLE_EQ(p.est[1].x(), 12.0);
  EXPECT_DOUBLE_EQ(p.t[1], 0.1);  // the pair carries GT's time
  // A wider tolerance pairs 0.25 with 0.2 or 0.3 (|dt| equal: the later one).
  const PairedSamples wide = pair_samples(est, gt, {Pairing::kTime, 0.06});
  EXPECT_EQ(wide.size(), 3u);
}

TEST(TimePairing, InvalidEstimatesAreNotPaired) {
  Trajectory gt = line("gt", {0, 1, 2}, {0, 1, 2});
  Trajectory est = line("est", {0, 1, 2}, {0, 1, 2});
  est.has_valid_column = true;
  est.samples[1].valid = false;
  const PairedSamples p = pair_samples(est, gt, {Pairing::kTime, 0.01});
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p.gt_index[1], 2u);
}

TEST(TimePairing, ErrorsSayWhy) {
  const Trajectory gt = line("gt", {0, 1}, {0, 1});
  const Trajectory late = line("est", {100, 101}, {0, 1});
  try {
    pair_samples(late, gt, {Pairing::kTime, 0.01});
    FAIL() << "no error";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("no valid EST sample lies within"), std::string::npos) << e.what();
  }
  const Trajectory untimed = line("untimed", {}, {0, 1});
  EXPECT_THROW(pair_samples(untimed, gt, {Pairing::kTime, 0.01}), EvalError);
}

TEST(IndexPairing, InterpolatesEstAtEachGtPosition) {
  // n_gt = 5: u = 0, .25, .5, .75, 1. n_est = 3 (u = 0, .5, 1) with x = 0, 10, 30.
  // EST at u: 0, 5, 10, 20, 30.
  const Trajectory gt = line("gt", {}, {0, 0, 0, 0, 0});
  const Trajectory est = line("est", {}, {0, 10, 30});
  const PairedSamples p = pair_samples(est, gt, {Pairing::kIndex, 0});
  ASSERT_EQ(p.size(), 5u);
  const double want[] = {0, 5, 10, 20, 30};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(p.est[static_cast<std::size_t>(i)].x(), want[i], 1e-12) << i;
}

TEST(IndexPairing, MoreEstThanGtAndYawAlongTheShortArc) {
  // n_gt = 3 (u = 0, .5, 1); n_est = 4 (u = 0, 1/3, 2/3, 1) with yaw 170, 179, -179, -170 deg:
  // at u = .5, halfway between 179 and -179 deg: 180 deg, not 0.
  const double d = M_PI / 180;
  const Trajectory gt = line("gt", {}, {0, 0, 0}, {0, 0, 0});
  const Trajectory est = line("est", {}, {0, 3, 6, 9}, {170 * d, 179 * d, -179 * d, -170 * d});
  const PairedSamples p = pair_samples(est, gt, {Pairing::kIndex, 0});
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p.est[1].x(), 4.5, 1e-12);
  EXPECT_NEAR(std::abs(p.est_yaw[1]), M_PI, 1e-12);
  EXPECT_NEAR(p.est_yaw[2], -170 * d, 1e-12);
}

TEST(IndexPairing, SkipsGtWhoseNeighboursHaveNoPose) {
  // n_gt = 5, n_est = 5: GT i sits exactly on EST row i; row 2 invalid -> GT 2 unpaired.
  const Trajectory gt = line("gt", {}, {0, 1, 2, 3, 4});
  Trajectory est = line("est", {}, {0, 1, 2, 3, 4});
  est.samples[2].valid = false;
  const PairedSamples p = pair_samples(est, gt, {Pairing::kIndex, 0});
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p.gt_index[2], 3u);
  // n_gt = 3 on n_est = 5: GT 1 at row 2 exactly (invalid) -> unpaired too.
  const Trajectory gt3 = line("gt", {}, {0, 2, 4});
  EXPECT_EQ(pair_samples(est, gt3, {Pairing::kIndex, 0}).size(), 2u);
}

TEST(IndexPairing, NeedsTwoSamples) {
  const Trajectory one = line("one", {}, {0});
  const Trajectory two = line("two", {}, {0, 1});
  EXPECT_THROW(pair_samples(one, two, {Pairing::kIndex, 0}), EvalError);
  EXPECT_THROW(pair_samples(two, one, {Pairing::kIndex, 0}), EvalError);
}

TEST(Pairing, ParseNames) {
  EXPECT_EQ(parse_pairing("time"), Pairing::kTime);
  EXPECT_EQ(parse_pairing("index"), Pairing::kIndex);
  EXPECT_THROW(parse_pairing("frame"), EvalError);
}
