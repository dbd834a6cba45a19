// Ground-truth interpolation: linear in position, slerp in rotation, no extrapolation, no
// bridging of dropouts.
#include <gtest/gtest.h>

#include <cmath>

#include "yolotag/geometry.hpp"
#include "yolotag/ros1/pose_track.hpp"

using yolotag::ros1::PoseTrack;

namespace {
Eigen::Isometry3d pose(double x, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = yolotag::rotation_from_rpy(0, 0, yaw);
  p.translation() = Eigen::Vector3d(x, 2 * x, 1.0);
  return p;
}
}  // namespace

TEST(PoseTrack, InterpolatesPositionLinearlyAndRotationBySlerp) {
  PoseTrack track;
  track.add(10.0, pose(0.0, 0.0));
  track.add(10.1, pose(1.0, 1.0));
  const auto mid = track.at(10.025, 0.5);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(mid->translation().y(), 0.5, 1e-12);
  // Slerp about one axis is linear in angle.
  EXPECT_NEAR(yolotag::yaw_of(mid->rotation()), 0.25, 1e-12);
}

TEST(PoseTrack, SlerpTakesTheShortWayAcrossPi) {
  PoseTrack track;
  track.add(0.0, pose(0.0, 3.0));
  track.add(1.0, pose(0.0, -3.0));  // 0.283 rad apart through pi, not 6 rad
  const auto mid = track.at(0.5, 2.0);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(std::abs(yolotag::yaw_of(mid->rotation())), M_PI, 1e-9);
}

TEST(PoseTrack, ExactStampsOutOfOrderSamplesAndDuplicates) {
  PoseTrack track;
  track.add(2.0, pose(2.0, 0.0));
  track.add(1.0, pose(1.0, 0.0));  // out of order
  track.add(3.0, pose(3.0, 0.0));
  track.add(3.0, pose(30.0, 0.0));  // same stamp: the later sample wins
  EXPECT_EQ(track.size(), 3u);
  EXPECT_DOUBLE_EQ(track.at(2.0, 1.0)->translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(track.at(3.0, 1.0)->translation().x(), 30.0);
  EXPECT_NEAR(track.at(1.5, 1.0)->translation().x(), 1.5, 1e-12);
}

TEST(PoseTrack, NoExtrapolationAndNoBridgingOfGaps) {
  PoseTrack track;
  EXPECT_FALSE(track.at(0.0, 1.0));
  track.add(1.0, pose(1.0, 0.0));
  track.add(1.01, pose(1.01, 0.0));
  track.add(2.0, pose(2.0, 0.0));  // 0.99 s dropout before this one
  EXPECT_FALSE(track.at(0.999, 0.1));
  EXPECT_FALSE(track.at(2.001, 0.1));
  EXPECT_TRUE(track.at(1.005, 0.1));
  EXPECT_FALSE(track.at(1.5, 0.1));
  EXPECT_TRUE(track.at(1.5, 1.0));
}
