// Poses from the real detector and solver: a run recorded by bag_record and replayed by the
// bag source gives the same poses as the run itself, row for row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <geometry_msgs/TransformStamped.h>
#include <rosbag/bag.h>

#include "tag_frames.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

const fs::path kConfig = fs::path(YOLOTAG_SOURCE_DIR) / "pipelines" / "config";

using bag::testing::slurp;

RunStats run(const std::string& yaml, const fs::path& dir) {
  return bag::testing::run_pipeline_yaml(yaml, "pose_roundtrip.yaml", dir);
}

// A pass along the wall at 2.5 m, facing it (yaw 90 deg), with a little roll and pitch.
Eigen::Isometry3d body_at(double t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = rotation_from_rpy(0.02 * std::sin(3 * t), 0.03 * std::cos(2 * t), M_PI / 2 + 0.1 * std::sin(t));
  p.translation() = Eigen::Vector3d(2.0 + 0.8 * t, 3.5 + 0.1 * std::cos(t), 0.9 + 0.05 * t);
  return p;
}

}  // namespace

TEST(BagPoseRoundTrip, DetectorAndSolverPosesAreIdenticalAfterRecordAndReplay) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  for (const char* name : {"apriltag", "epnp"}) {
    if (!registry.find(name)) GTEST_SKIP() << "plugin '" << name << "' is not built here";
  }
  const fs::path dir = fs::temp_directory_path() / "yolotag_bag_pose_roundtrip";
  fs::remove_all(dir);
  fs::create_directories(dir);

  // The flight: 30 frames at 15 Hz, motion capture at 100 Hz.
  const CameraModel camera = CameraModel::load_yaml(kConfig / "bebop2_camera.yaml");
  const LandmarkMap map = LandmarkMap::load_yaml(kConfig / "lab_wall_map.yaml");
  const Eigen::Isometry3d body_from_camera = CameraMount{}.body_from_camera();
  {
    rosbag::Bag bag((dir / "flight.bag").string(), rosbag::bagmode::Write);
    for (int i = 0; i <= 200; ++i) {
      const double t = 0.01 * i;
      geometry_msgs::TransformStamped m;
      m.header.stamp = ros1::to_ros_time(50.0 + t);
      m.transform = ros1::to_transform_msg(body_at(t));
      bag.write("/vicon/bebop/bebop", m.header.stamp, m);
    }
    for (int k = 0; k < 30; ++k) {
      const double t = 0.005 + k / 15.0;
      sensor_msgs::Image m = ros1::to_image_msg(bag::testing::render_tags(camera, map, body_at(t) * body_from_camera));
      m.header.stamp = ros1::to_ros_time(50.0 + t);
      bag.write("/bebop/image_raw", m.header.stamp, m);
    }
  }
  const std::string world = "camera: {calibration: " + (kConfig / "bebop2_camera.yaml").string() +
                            "}\nmap: " + (kConfig / "lab_wall_map.yaml").string() +
                            "\ndetector: {plugin: apriltag}\nsolver: {plugin: epnp}\n";
  const RunStats direct = run(world +
                                  "source: {plugin: bag, path: flight.bag, image_topic: /bebop/image_raw, "
                                  "gt_topic: /vicon/bebop/bebop}\n"
                                  "sinks:\n  - {plugin: csv, path: direct.csv}\n"
                                  "  - {plugin: bag_record, path: recorded.bag}\n",
                              dir);
  ASSERT_TRUE(direct.error.empty()) << direct.error;
  const RunStats replay = run(world +
                                  "source: {plugin: bag, path: recorded.bag, gt_topic: /yolotag/ground_truth}\n"
                                  "sinks: [{plugin: csv, path: replay.csv}]\n",
                              dir);
  ASSERT_TRUE(replay.error.empty()) << replay.error;

  EXPECT_EQ(direct.frames, 30u);
  EXPECT_EQ(replay.frames, 30u);
  // Not a vacuous identity: the solver found most poses, close to the truth.
  EXPECT_GE(direct.valid_poses, 25u);
  EXPECT_EQ(replay.valid_poses, direct.valid_poses);
  const std::string a = slurp(dir / "direct.csv"), b = slurp(dir / "replay.csv");
  EXPECT_EQ(a, b);
  std::istringstream rows(a);
  std::string line;
  std::getline(rows, line);  // header
  int checked = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() < 17 || f[2] != "1") continue;
    // x, y, z against gt_x, gt_y, gt_z (the last four columns).
    const std::size_t g = f.size() - 4;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::stod(f[3 + i]), std::stod(f[g + i]), 0.05) << line;
    ++checked;
  }
  EXPECT_GE(checked, 25);
  fs::remove_all(dir);
}

// The issue's own case: a simulated flight, recorded and replayed, gives the same poses as the
// direct run — every pose column of every row, and the ground truth rides along in the bag.
TEST(BagPoseRoundTrip, SimFlightRecordedAndReplayedGivesTheSamePoses) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  for (const char* name : {"sim", "apriltag", "epnp"})
    if (!registry.find(name)) GTEST_SKIP() << "plugin '" << name << "' is not built here";
  const fs::path dir = fs::current_path() / "tmp" / "sim_roundtrip";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string world = "camera: {calibration: " + (kConfig / "bebop2_camera.yaml").string() +
                            "}\nmap: " + (kConfig / "lab_wall_map.yaml").string() +
                            "\ndetector: {plugin: apriltag, decimate: 2}\nsolver: {plugin: epnp}\n";
  const RunStats direct = run(world +
                                  "source: {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 3, duration_s: 2}\n"
                                  "sinks:\n  - {plugin: csv, path: direct.csv}\n"
                                  "  - {plugin: bag_record, path: flight.bag}\n",
                              dir);
  ASSERT_EQ(direct.error, "");
  ASSERT_GE(direct.frames, 55u);
  const RunStats replay = run(world +
                                  "source: {plugin: bag, path: flight.bag, gt_topic: /yolotag/ground_truth}\n"
                                  "sinks: [{plugin: csv, path: replay.csv}]\n",
                              dir);
  ASSERT_EQ(replay.error, "");
  EXPECT_EQ(replay.frames, direct.frames);
  EXPECT_GT(direct.valid_poses, direct.frames * 9 / 10);
  // frame, t, valid, pose, markers, reprojection error and ground truth: identical text.
  EXPECT_EQ(slurp(dir / "replay.csv"), slurp(dir / "direct.csv"));
}
