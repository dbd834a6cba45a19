// The `bag_record` sink: what it records is replayed exactly by the `bag` source and read by
// ROS's own Python rosbag.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <geometry_msgs/PoseStamped.h>
#include <opencv2/core.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/PointCloud.h>

#include "detections_msg.hpp"
#include "ros_master.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"
#include "yolotag/ros1/convert.hpp"

using namespace yolotag;
using yolotag::testkit::HarnessOptions;
using yolotag::testkit::PluginHarness;
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d pose_at(int k) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = rotation_from_rpy(0.01 * k, -0.02, 0.1 * k - 1.0);
  p.translation() = Eigen::Vector3d(0.1 * k, 2.0 - 0.05 * k, 0.9 + 0.001 * k);
  return p;
}

cv::Mat image_at(int k, bool gray) {
  cv::Mat m(48, 64, gray ? CV_8UC1 : CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(7 + k));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

// Frame k: stamp 0.05 k (starting at 0, as sim clocks do), an image, ground truth, a pose
// on even frames only, detections on frames that are not multiples of 3.
FrameResult result_at(int k, bool gray = false) {
  FrameResult r;
  r.index = static_cast<std::uint64_t>(k);
  r.frame.seq = static_cast<std::uint64_t>(k);
  r.frame.t = 0.05 * k;
  r.frame.image = image_at(k, gray);
  r.frame.gt_world_from_body = pose_at(k);
  if (k % 3 != 0) {
    Detection d;
    d.id = 1 + k % 8;
    d.confidence = 0.5 + 0.01 * k;
    d.corners = {cv::Point2d(10.25 + k, 5.5), cv::Point2d(20.5, 5.75), cv::Point2d(20.0, 15.125),
                 cv::Point2d(10.0, 15.0)};
    d.detector = "apriltag";
    r.detections.push_back(d);
  }
  PoseEstimate p;
  p.t = r.frame.t;
  p.valid = k % 2 == 0;
  if (!p.valid) p.reason = "no markers";
  p.world_from_body = pose_at(k) * Eigen::Translation3d(0.01, 0, 0);
  r.raw_pose = p;
  r.pose = p;
  return r;
}

class BagRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("yolotag_bag_record_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

void record(const std::string& path, int frames, const std::string& extra = "", bool gray = false,
            std::shared_ptr<const CameraModel> camera = nullptr) {
  HarnessOptions options;
  options.camera = camera;
  PluginHarness h("plugin: bag_record\npath: " + path + "\n" + extra, PluginKind::kSink, options);
  for (int k = 0; k < frames; ++k) h.write(result_at(k, gray));
  h.close();
}

}  // namespace

TEST_F(BagRecordTest, RecordedRunReplaysExactlyThroughTheBagSource) {
  for (const std::string images : {"raw", "png"}) {
    const std::string path = (dir_ / ("run_" + images + ".bag")).string();
    record(path, 20, "images: " + images + "\n", images == "png");
    PluginHarness src("plugin: bag\npath: " + path +
                          "\nimage_topic: /camera/image_raw\ngt_topic: /yolotag/ground_truth\n",
                      PluginKind::kSource);
    const auto frames = src.pull();
    ASSERT_EQ(frames.size(), 20u) << images;
    for (int k = 0; k < 20; ++k) {
      EXPECT_DOUBLE_EQ(frames[k].t, 0.05 * k) << k;  // t = 0 survives (header stamp)
      EXPECT_EQ(cv::norm(frames[k].image, image_at(k, images == "png"), cv::NORM_INF), 0.0) << k;
      ASSERT_TRUE(frames[k].gt_world_from_body) << k;
      EXPECT_TRUE(frames[k].gt_world_from_body->matrix().isApprox(pose_at(k).matrix(), 1e-12)) << k;
    }
  }
}

TEST_F(BagRecordTest, PosesAndDetectionsAreInTheBag) {
  const std::string path = (dir_ / "run.bag").string();
  record(path, 12, "raw_pose_topic: /yolotag/raw_pose\n");
  rosbag::Bag bag(path);
  int poses = 0, clouds = 0;
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/yolotag/pose"))) {
    auto p = m.instantiate<geometry_msgs::PoseStamped>();
    ASSERT_TRUE(p);
    const int k = static_cast<int>(std::lround(ros1::to_seconds(p->header.stamp) / 0.05));
    EXPECT_EQ(k % 2, 0) << "an invalid pose was recorded";
    EXPECT_EQ(p->header.frame_id, "map");
    EXPECT_TRUE(ros1::from_pose_msg(p->pose).isApprox(result_at(k).pose->world_from_body, 1e-12));
    ++poses;
  }
  EXPECT_EQ(poses, 6);
  EXPECT_EQ(rosbag::View(bag, rosbag::TopicQuery("/yolotag/raw_pose")).size(), 6u);
  for (const auto& m : rosbag::View(bag, rosbag::TopicQuery("/yolotag/detections"))) {
    auto c = m.instantiate<sensor_msgs::PointCloud>();
    ASSERT_TRUE(c);
    const int k = static_cast<int>(std::lround(ros1::to_seconds(c->header.stamp) / 0.05));
    const auto dets = bag::from_detections_msg(*c);
    const auto& want = result_at(k).detections;
    ASSERT_EQ(dets.size(), want.size()) << k;  // empty clouds for frames without markers
    for (std::size_t i = 0; i < dets.size(); ++i) {
      EXPECT_EQ(dets[i].id, want[i].id);
      EXPECT_NEAR(dets[i].confidence, want[i].confidence, 1e-6);
      for (int c2 = 0; c2 < 4; ++c2) {
        EXPECT_NEAR(dets[i].corners[c2].x, want[i].corners[c2].x, 1e-4);
        EXPECT_NEAR(dets[i].corners[c2].y, want[i].corners[c2].y, 1e-4);
      }
    }
    ++clouds;
  }
  EXPECT_EQ(clouds, 12);
}

TEST_F(BagRecordTest, PythonRosbagReadsTheRecording) {
  const std::string path = (dir_ / "py.bag").string();
  const auto camera = std::make_shared<CameraModel>(
      64, 48, cv::Matx33d(50, 0, 32, 0, 51, 24, 0, 0, 1), std::array<double, 5>{0.1, 0, 0, 0, 0});
  record(path, 10, "", false, camera);
  ros1::testing::ChildProcess py(ros1::testing::python_command(
      std::string(YOLOTAG_SOURCE_DIR) + "/plugins/sinks/bag_record/tests/read_bag.py", {path}));
  ASSERT_EQ(py.wait(std::chrono::seconds(60)), 0) << py.output();
  const std::string out = py.output();
  EXPECT_NE(out.find("info /camera/image_raw sensor_msgs/Image 10"), std::string::npos) << out;
  EXPECT_NE(out.find("info /camera/camera_info sensor_msgs/CameraInfo 10"), std::string::npos) << out;
  EXPECT_NE(out.find("info /yolotag/pose geometry_msgs/PoseStamped 5"), std::string::npos) << out;
  EXPECT_NE(out.find("info /yolotag/ground_truth geometry_msgs/PoseStamped 10"), std::string::npos) << out;
  EXPECT_NE(out.find("info /yolotag/detections sensor_msgs/PointCloud 10"), std::string::npos) << out;

  // Every pose line carries the numbers we wrote, bit for bit (repr of a double round-trips).
  std::istringstream lines(out);
  std::string line;
  int poses = 0, images = 0;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string kind, topic, stamp;
    f >> kind;
    if (kind == "pose") {
      double x, y, z, qw, qx, qy, qz;
      f >> topic >> stamp >> x >> y >> z >> qw >> qx >> qy >> qz;
      const int k = static_cast<int>(std::lround(std::stod(stamp) / 0.05));
      const Eigen::Isometry3d want = topic == "/yolotag/pose" ? result_at(k).pose->world_from_body : pose_at(k);
      const geometry_msgs::Pose w = ros1::to_pose_msg(want);
      EXPECT_EQ(x, w.position.x) << line;
      EXPECT_EQ(y, w.position.y) << line;
      EXPECT_EQ(z, w.position.z) << line;
      EXPECT_EQ(qw, w.orientation.w) << line;
      EXPECT_EQ(qz, w.orientation.z) << line;
      ++poses;
    } else if (kind == "image") {
      std::string enc;
      int w, h;
      long sum;
      f >> topic >> stamp >> enc >> w >> h >> sum;
      const int k = static_cast<int>(std::lround(std::stod(stamp) / 0.05));
      EXPECT_EQ(enc, "bgr8");
      EXPECT_EQ(w, 64);
      EXPECT_EQ(h, 48);
      EXPECT_EQ(sum, static_cast<long>(cv::sum(image_at(k, false))[0] + cv::sum(image_at(k, false))[1] +
                                       cv::sum(image_at(k, false))[2]))
          << line;
      ++images;
    }
  }
  EXPECT_EQ(poses, 15);
  EXPECT_EQ(images, 10);
}

TEST_F(BagRecordTest, UnwritablePathIsAConfigError) {
  fs::create_directories(dir_ / "ro");
  const std::string path = (dir_ / "ro").string();  // a folder, not a file
  try {
    PluginHarness h("plugin: bag_record\npath: " + path + "\n", PluginKind::kSink);
    FAIL() << "a folder was accepted as the bag";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}
