#include <gtest/gtest.h>

#include "yolotag/yolo_format/labels.hpp"

using namespace yolotag;

namespace {
Detection square(double x, double y, double side) {
  Detection d;
  d.id = 3;
  d.corners = {cv::Point2d(x, y), cv::Point2d(x + side, y), cv::Point2d(x + side, y + side), cv::Point2d(x, y + side)};
  return d;
}
}  // namespace

TEST(YoloFormat, BoxAndKeypointsNormalisedFromThePixelEdges) {
  const auto line = yolo::pose_label(square(9.5, 19.5, 10), 1, 100, 50);
  ASSERT_TRUE(line);
  const yolo::PoseLabel l = yolo::parse_pose_label(*line);
  EXPECT_EQ(l.class_index, 1);
  EXPECT_NEAR(l.cx, 0.15, 1e-6);
  EXPECT_NEAR(l.cy, 0.5, 1e-6);
  EXPECT_NEAR(l.w, 0.1, 1e-6);
  EXPECT_NEAR(l.h, 0.2, 1e-6);
  EXPECT_NEAR(l.kx[0], 0.1, 1e-6);
  EXPECT_EQ(l.kv[0], 2);
}

TEST(YoloFormat, SmallOrOutsideMarkersGetNoLabelAndOutsideCornersAreInvisible) {
  EXPECT_FALSE(yolo::pose_label(square(200, 10, 10), 0, 100, 50));           // outside
  EXPECT_FALSE(yolo::pose_label(square(10, 10, 5), 0, 100, 50, 8.0));        // under min_side
  EXPECT_TRUE(yolo::pose_label(square(10, 10, 5), 0, 100, 50));              // no minimum
  const auto cut = yolo::pose_label(square(95, 10, 10), 0, 100, 50);         // half outside
  ASSERT_TRUE(cut);
  const yolo::PoseLabel l = yolo::parse_pose_label(*cut);
  EXPECT_EQ(l.kv[0], 2);
  EXPECT_EQ(l.kv[1], 0);
  EXPECT_EQ(l.kx[1], 0.0);
}
