// Conversions between framework types and ROS 1 messages: round trips and the errors.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "yolotag/geometry.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"

using namespace yolotag;
using namespace yolotag::ros1;

namespace {

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = rotation_from_rpy(0.1, -0.2, 2.9);
  p.translation() = Eigen::Vector3d(1.5, -2.25, 0.95);
  return p;
}

cv::Mat pattern(int type) {
  cv::Mat m(7, 11, type);
  cv::randu(m, 0, 256);
  return m;
}

}  // namespace

TEST(RosTime, RoundsToNanosecondsAndRejectsNegative) {
  EXPECT_EQ(to_ros_time(12.5), ros::Time(12, 500000000));
  EXPECT_EQ(to_ros_time(0.9999999999), ros::Time(1, 0));  // rounding carries
  EXPECT_NEAR(to_seconds(to_ros_time(1700000000.033333)), 1700000000.033333, 1e-6);
  EXPECT_THROW(to_ros_time(-0.1), std::invalid_argument);
  EXPECT_THROW(to_ros_time(std::nan("")), std::invalid_argument);
}

TEST(PoseMsg, RoundTripKeepsThePose) {
  const Eigen::Isometry3d p = some_pose();
  const Eigen::Isometry3d back = from_pose_msg(to_pose_msg(p));
  EXPECT_TRUE(back.matrix().isApprox(p.matrix(), 1e-12));
  const Eigen::Isometry3d back_tf = from_transform_msg(to_transform_msg(p));
  EXPECT_TRUE(back_tf.matrix().isApprox(p.matrix(), 1e-12));
  // REP-103 both sides: yaw 2.9 rad stays yaw 2.9 rad.
  EXPECT_NEAR(to_xyz_yaw(back).yaw, 2.9, 1e-12);
}

TEST(PoseMsg, NormalisesAndRejectsBadQuaternions) {
  geometry_msgs::Pose msg;
  msg.orientation.w = 2.0;  // not unit: a rounding publisher
  EXPECT_TRUE(from_pose_msg(msg).linear().isApprox(Eigen::Matrix3d::Identity()));
  msg.orientation.w = 0.0;  // all zero: uninitialised message
  EXPECT_THROW(from_pose_msg(msg), std::invalid_argument);
}

TEST(CameraInfo, RoundTripAndErrors) {
  const CameraModel cam(856, 480, cv::Matx33d(537.29, 0, 427.33, 0, 527.0, 240.23, 0, 0, 1),
                        {0.004974, -0.00013, -0.001212, 0.002192, 0.0}, "bebop_front");
  sensor_msgs::CameraInfo info = to_camera_info(cam);
  EXPECT_EQ(info.distortion_model, "plumb_bob");
  EXPECT_DOUBLE_EQ(info.P[2], 427.33);
  const CameraModel back = from_camera_info(info);
  EXPECT_EQ(back.width(), 856);
  EXPECT_DOUBLE_EQ(back.fy(), 527.0);
  EXPECT_DOUBLE_EQ(back.distortion()[3], 0.002192);

  info.distortion_model = "equidistant";
  EXPECT_THROW(from_camera_info(info), std::invalid_argument);
  info.distortion_model = "plumb_bob";
  info.K[0] = 0;
  EXPECT_THROW(from_camera_info(info), std::invalid_argument);
}

TEST(ImageMsg, RawRoundTripsAreExact) {
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat m = pattern(type);
    const sensor_msgs::Image msg = to_image_msg(m);
    EXPECT_EQ(msg.encoding, type == CV_8UC1 ? "mono8" : "bgr8");
    const cv::Mat back = image_from_msg(msg);
    ASSERT_EQ(back.type(), type);
    EXPECT_EQ(cv::norm(back, m, cv::NORM_INF), 0.0);
  }
}

TEST(ImageMsg, Rgb8IsSwappedToBgrAndPaddedRowsAreRead) {
  const cv::Mat bgr = pattern(CV_8UC3);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  sensor_msgs::Image msg;
  msg.encoding = "rgb8";
  msg.width = static_cast<uint32_t>(rgb.cols);
  msg.height = static_cast<uint32_t>(rgb.rows);
  msg.step = msg.width * 3 + 5;  // padded rows
  msg.data.assign(msg.step * msg.height, 0xEE);
  for (int r = 0; r < rgb.rows; ++r) std::memcpy(&msg.data[r * msg.step], rgb.ptr(r), rgb.cols * 3);
  const cv::Mat back = image_from_msg(msg);
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
}

TEST(ImageMsg, UnsupportedEncodingAndShortDataAreNamed) {
  sensor_msgs::Image msg = to_image_msg(pattern(CV_8UC1));
  msg.encoding = "16UC1";
  try {
    image_from_msg(msg);
    FAIL() << "16UC1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'16UC1'"), std::string::npos) << e.what();
  }
  msg.encoding = "mono8";
  msg.data.resize(10);
  EXPECT_THROW(image_from_msg(msg), std::invalid_argument);
}

TEST(CompressedMsg, PngIsLosslessJpegDecodesAndOthersFail) {
  const cv::Mat m = pattern(CV_8UC3);
  const sensor_msgs::CompressedImage png = to_png_msg(m);
  EXPECT_EQ(png.format, "bgr8; png compressed bgr8");
  EXPECT_EQ(cv::norm(image_from_compressed(png), m, cv::NORM_INF), 0.0);

  sensor_msgs::CompressedImage jpeg;
  jpeg.format = "jpeg";
  cv::Mat flat(16, 16, CV_8UC3, cv::Scalar(10, 120, 230));
  cv::imencode(".jpg", flat, jpeg.data, {cv::IMWRITE_JPEG_QUALITY, 95});
  const cv::Mat decoded = image_from_compressed(jpeg);
  ASSERT_EQ(decoded.type(), CV_8UC3);
  EXPECT_LT(cv::norm(decoded, flat, cv::NORM_INF), 4.0);  // jpeg is lossy, but not by much

  sensor_msgs::CompressedImage h264;
  h264.format = "h264";
  EXPECT_THROW(image_from_compressed(h264), std::invalid_argument);
  jpeg.data.resize(20);  // cut off
  EXPECT_THROW(image_from_compressed(jpeg), std::invalid_argument);
}
