// The `ros` sink against a real rosmaster, received by a rospy node in another process (so
// messages really cross the wire: roscpp would short-cut a subscriber in this process).
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include "ros_master.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"
#include "yolotag/ros1/convert.hpp"

using namespace yolotag;
using yolotag::ros1::testing::ChildProcess;
using yolotag::ros1::testing::python_command;
using yolotag::testkit::PluginHarness;

namespace {

const std::string kScript = std::string(YOLOTAG_SOURCE_DIR) + "/plugins/sinks/ros/tests/sub_poses.py";

Eigen::Isometry3d pose_at(int k) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = rotation_from_rpy(0.02, -0.01, 0.3 * k - 1.5);
  p.translation() = Eigen::Vector3d(0.25 * k - 1.0, 3.0 + 0.1 * k, 0.95);
  return p;
}

// Frame k from its stamp: roscpp overwrites header.seq with its own publish counter.
int frame_of(const std::string& stamp) {
  return static_cast<int>(std::lround((std::stod(stamp) - 1700000000.0) / 0.04));
}

FrameResult result_at(int k) {
  FrameResult r;
  r.index = static_cast<std::uint64_t>(k);
  r.frame.seq = static_cast<std::uint64_t>(k);
  r.frame.t = 1700000000.0 + 0.04 * k;
  r.frame.image = cv::Mat(120, 160, CV_8UC1, cv::Scalar(100));
  Detection d;
  d.id = 3;
  d.corners = {cv::Point2d(40, 30), cv::Point2d(90, 32), cv::Point2d(88, 80), cv::Point2d(42, 78)};
  r.detections.push_back(d);
  PoseEstimate p;
  p.t = r.frame.t;
  p.valid = k != 4 && k != 9;  // two frames without a pose: nothing may be published for them
  p.world_from_body = pose_at(k);
  if (k % 2 == 0) {
    Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
    c.diagonal() << 0.01, 0.02, 0.03, 0.004, 0.005, 0.006;
    c(0, 1) = c(1, 0) = 0.001;
    p.covariance = c;
  }
  r.pose = p;
  r.raw_pose = p;
  return r;
}

}  // namespace

TEST(RosSink, PosesOdometryTfAndImagesReachARospyNode) {
  // The first annotated image lands in the test folder (build/plugins/sinks/ros) to look at.
  ChildProcess listener(python_command(kScript, {"10", "3", "40", "ros_sink_annotated.png"}));
  PluginHarness h(
      "plugin: ros\nwait_for_subscribers: 1\nwait_timeout: 30\nimage_topic: /yolotag/image\n"
      "fallback_covariance: [1, 1, 1, 0.1, 0.1, 0.1]\n",
      PluginKind::kSink);
  for (int k = 0; k < 12; ++k) h.write(result_at(k));
  // The image publisher counts its subscriber only once connected; keep publishing frames
  // until the listener has the images it asked for.
  for (int k = 12; k < 200 && listener.running(); ++k) {
    FrameResult r = result_at(k);
    r.pose->valid = false;  // images only
    h.write(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(listener.wait(std::chrono::seconds(40)), 0) << listener.output();
  h.close();

  std::istringstream lines(listener.output());
  std::string line;
  std::map<std::string, int> n;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string kind;
    f >> kind;
    if (kind == "pose") {
      int roscpp_seq;
      std::string stamp, frame;
      double x, y, z, qw, qx, qy, qz;
      f >> roscpp_seq >> stamp >> frame >> x >> y >> z >> qw >> qx >> qy >> qz;
      const int seq = frame_of(stamp);
      ASSERT_TRUE(seq != 4 && seq != 9) << "an invalid pose was published: " << line;
      const geometry_msgs::Pose want = ros1::to_pose_msg(pose_at(seq));
      EXPECT_EQ(frame, "map");
      EXPECT_EQ(x, want.position.x) << line;  // float64 end to end: bit-exact
      EXPECT_EQ(y, want.position.y) << line;
      EXPECT_EQ(z, want.position.z) << line;
      EXPECT_EQ(qw, want.orientation.w) << line;
      EXPECT_EQ(qz, want.orientation.z) << line;
      const ros::Time t = ros1::to_ros_time(1700000000.0 + 0.04 * seq);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%u.%09u", t.sec, t.nsec);
      EXPECT_EQ(stamp, buf);
      // REP-103: the yaw we sent is the yaw ROS sees.
      Eigen::Quaterniond q(qw, qx, qy, qz);
      EXPECT_NEAR(yaw_of(q.toRotationMatrix()), wrap_angle(0.3 * seq - 1.5), 1e-9);
    } else if (kind == "odom") {
      std::string stamp, frame, child;
      double x, c0, c7, c35, c1;
      f >> stamp >> frame >> child >> x >> c0 >> c7 >> c35 >> c1;
      const int seq = frame_of(stamp);
      EXPECT_EQ(frame, "map");
      EXPECT_EQ(child, "base_link");
      EXPECT_EQ(x, pose_at(seq).translation().x());
      if (seq % 2 == 0) {  // the solver's covariance, row-major x y z roll pitch yaw
        EXPECT_EQ(c0, 0.01);
        EXPECT_EQ(c7, 0.02);
        EXPECT_EQ(c35, 0.006);
        EXPECT_EQ(c1, 0.001);
      } else {  // the fallback
        EXPECT_EQ(c0, 1.0);
        EXPECT_EQ(c35, 0.1);
        EXPECT_EQ(c1, 0.0);
      }
    } else if (kind == "tf") {
      std::string stamp, parent, child;
      double x;
      f >> stamp >> parent >> child >> x;
      EXPECT_EQ(x, pose_at(frame_of(stamp)).translation().x()) << line;
      EXPECT_EQ(parent, "map");
      EXPECT_EQ(child, "base_link");
    } else if (kind == "image") {
      int seq, w, hgt, green;
      std::string enc;
      f >> seq >> enc >> w >> hgt >> green;
      EXPECT_EQ(enc, "bgr8");
      EXPECT_EQ(w, 160);
      EXPECT_EQ(hgt, 120);
      EXPECT_GT(green, 50) << "no detection outline drawn";
    } else {
      continue;
    }
    ++n[kind];
  }
  EXPECT_EQ(n["pose"], 10);
  EXPECT_EQ(n["odom"], 10);
  EXPECT_EQ(n["tf"], 10);
  EXPECT_GE(n["image"], 3);
}

TEST(RosSink, BadParametersAreConfigErrors) {
  try {
    PluginHarness h("plugin: ros\nfallback_covariance: [1, 2]\n", PluginKind::kSink);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fallback_covariance"), std::string::npos) << e.what();
  }
}

TEST(RosSink, NoSubscriberWithinTheTimeoutIsAStageError) {
  PluginHarness h("plugin: ros\npose_topic: /nobody/listens\nodom_topic: ''\npublish_tf: false\n"
                  "wait_for_subscribers: 1\nwait_timeout: 0.3\n",
                  PluginKind::kSink);
  try {
    h.write(result_at(0));
    FAIL() << "published without the subscriber it was told to wait for";
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("/nobody/listens"), std::string::npos) << e.what();
  }
}

// One master for this binary (roscpp reads ROS_MASTER_URI once per process); gtest owns it.
static ::testing::Environment* const kMaster =
    ::testing::AddGlobalTestEnvironment(new yolotag::ros1::testing::RosMasterEnvironment);
