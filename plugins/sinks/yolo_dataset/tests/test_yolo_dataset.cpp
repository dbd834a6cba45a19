// yolo_dataset: the label line format, the split rule, and a whole dataset written from a
// simulated flight (the sim source feeding the sink, both loaded as users load them).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "yolotag/yolo_format/labels.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

Detection marker(int id, std::array<cv::Point2d, 4> c, double confidence = 1.0) {
  Detection d;
  d.id = id;
  d.corners = c;
  d.confidence = confidence;
  return d;
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(YoloLabels, LineHoldsClassBoxAndCornersInUltralyticsCoordinates) {
  // A 40 x 20 px marker; OpenCV pixel centres, so edges sit half a pixel further out.
  const Detection d = marker(3, {cv::Point2d(99.5, 49.5), {139.5, 49.5}, {139.5, 69.5}, {99.5, 69.5}});
  const auto line = yolo::pose_label(d, 2, 200, 100);
  ASSERT_TRUE(line.has_value());
  const yolo::PoseLabel l = yolo::parse_pose_label(*line);
  EXPECT_EQ(l.class_index, 2);
  EXPECT_NEAR(l.cx, 120.0 / 200, 1e-6);
  EXPECT_NEAR(l.cy, 60.0 / 100, 1e-6);
  EXPECT_NEAR(l.w, 40.0 / 200, 1e-6);
  EXPECT_NEAR(l.h, 20.0 / 100, 1e-6);
  EXPECT_NEAR(l.kx[0], 100.0 / 200, 1e-6);
  EXPECT_NEAR(l.ky[2], 70.0 / 100, 1e-6);
  for (int v : l.kv) EXPECT_EQ(v, 2);
}

TEST(YoloLabels, CornersOutsideTheImageAreUnlabelledAndTheBoxIsClipped) {
  const Detection d = marker(1, {cv::Point2d(-10.5, 10), {20, 10}, {20, 30}, {-10.5, 30}});
  const yolo::PoseLabel l = yolo::parse_pose_label(*yolo::pose_label(d, 0, 100, 50));
  EXPECT_EQ(l.kv[0], 0);
  EXPECT_EQ(l.kx[0], 0.0);
  EXPECT_EQ(l.kv[1], 2);
  EXPECT_NEAR(l.cx - l.w / 2, 0.0, 1e-6);  // clipped at the left edge
  EXPECT_NEAR(l.cx + l.w / 2, 20.5 / 100, 1e-6);
  // Entirely outside: no line.
  EXPECT_FALSE(yolo::pose_label(marker(1, {cv::Point2d(-50, 1), {-20, 1}, {-20, 9}, {-50, 9}}), 0, 100, 50).has_value());
  EXPECT_THROW(yolo::parse_pose_label("0 0.5 0.5 0.1"), std::invalid_argument);
}

TEST(YoloLabels, SplitsAreDeterministicBlockwiseAndProportional) {
  const std::array<double, 3> f{0.7, 0.2, 0.1};
  int count[3] = {0, 0, 0};
  int changed_by_seed = 0;
  for (std::uint64_t seq = 0; seq < 30000; ++seq) {
    const yolo::Split s = yolo::split_of(seq, 30, 4, f);
    EXPECT_EQ(s, yolo::split_of(seq, 30, 4, f));
    EXPECT_EQ(s, yolo::split_of(seq - seq % 30, 30, 4, f)) << "a block straddles splits at " << seq;
    ++count[static_cast<int>(s)];
    changed_by_seed += s != yolo::split_of(seq, 30, 5, f);
  }
  EXPECT_NEAR(count[0] / 30000.0, 0.7, 0.05);
  EXPECT_NEAR(count[1] / 30000.0, 0.2, 0.05);
  EXPECT_NEAR(count[2] / 30000.0, 0.1, 0.04);
  EXPECT_GT(changed_by_seed, 3000);
}

TEST(YoloDataset, WritesADatasetFromASimulatedFlight) {
  const std::string cfg = YOLOTAG_SOURCE_DIR "/pipelines/config/";
  testkit::HarnessOptions o;
  o.camera = std::make_shared<CameraModel>(CameraModel::load_yaml(cfg + "bebop2_camera.yaml"));
  o.map = std::make_shared<LandmarkMap>(LandmarkMap::load_yaml(cfg + "lab_wall_map.yaml"));
  Eigen::Isometry3d opt = Eigen::Isometry3d::Identity();
  opt.linear() = link_from_optical();
  o.body_from_camera = opt;
  testkit::PluginHarness source("plugin: sim\npreset: paper\nfps: 3\nduration_s: 20", PluginKind::kSource, o);
  const auto frames = source.pull();
  ASSERT_GT(frames.size(), 50u);  // the paper preset drops about 1 % of frames

  const fs::path dir = fresh_dir("yolotag_yolo_dataset_test");
  // Classes for ids 2..7 only: ids 1 and 8 must not be labelled.
  testkit::PluginHarness sink("plugin: yolo_dataset\npath: " + dir.string() +
                                  "\nclass_ids: [2, 3, 4, 5, 6, 7]\nsplit: [0.6, 0.2, 0.2]\nsplit_block: 5\nmin_confidence: 0.0",
                              PluginKind::kSink);
  std::map<std::string, const Frame*> by_name;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameResult r;
    r.index = k;
    r.frame = frames[k];
    sink.write(r);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06llu", static_cast<unsigned long long>(frames[k].seq));
    by_name[name] = &frames[k];
  }
  sink.close();

  const YAML::Node y = YAML::LoadFile((dir / "data.yaml").string());
  EXPECT_EQ(y["path"].as<std::string>(), fs::absolute(dir).string());
  EXPECT_EQ(y["train"].as<std::string>(), "images/train");
  EXPECT_EQ(y["kpt_shape"][0].as<int>(), 4);
  EXPECT_EQ(y["kpt_shape"][1].as<int>(), 3);
  EXPECT_EQ(y["names"][0].as<std::string>(), "marker_2");
  EXPECT_EQ(y["names"].size(), 6u);

  std::size_t images = 0, labels = 0, splits_used = 0;
  for (const char* split : {"train", "val", "test"}) {
    std::size_t in_split = 0;
    for (const auto& entry : fs::directory_iterator(dir / "images" / split)) {
      ++images;
      ++in_split;
      const std::string stem = entry.path().stem().string();
      ASSERT_TRUE(by_name.count(stem)) << stem;
      const Frame& f = *by_name[stem];
      const cv::Mat img = cv::imread(entry.path().string());
      EXPECT_EQ(img.cols, 856);
      EXPECT_EQ(img.rows, 480);
      const fs::path label = dir / "labels" / split / (stem + ".txt");
      ASSERT_TRUE(fs::exists(label)) << label;
      int expected = 0;
      for (const Detection& d : f.gt_markers) expected += (d.id >= 2 && d.id <= 7) ? 1 : 0;
      const auto ls = lines_of(label);
      EXPECT_EQ(static_cast<int>(ls.size()), expected) << stem;
      for (const std::string& line : ls) {
        const yolo::PoseLabel l = yolo::parse_pose_label(line);
        ASSERT_GE(l.class_index, 0);
        ASSERT_LT(l.class_index, 6);
        const int id = l.class_index + 2;
        const Detection* gt = nullptr;
        for (const Detection& d : f.gt_markers)
          if (d.id == id) gt = &d;
        ASSERT_NE(gt, nullptr) << "label for marker " << id << " that the frame does not show";
        for (int k = 0; k < 4; ++k) {
          if (l.kv[k] != 2) continue;
          EXPECT_NEAR(l.kx[k] * 856 - 0.5, gt->corners[k].x, 1e-3);
          EXPECT_NEAR(l.ky[k] * 480 - 0.5, gt->corners[k].y, 1e-3);
        }
        ++labels;
      }
    }
    splits_used += in_split > 0 ? 1 : 0;
  }
  EXPECT_EQ(images, frames.size());
  EXPECT_GT(labels, 100u);
  EXPECT_EQ(splits_used, 3u);
}

TEST(YoloDataset, RejectsBadParameters) {
  const fs::path dir = fresh_dir("yolotag_yolo_dataset_bad");
  auto make = [&](const std::string& extra) {
    testkit::PluginHarness h("plugin: yolo_dataset\npath: " + dir.string() + "\n" + extra, PluginKind::kSink);
  };
  EXPECT_THROW(make("split: [0.5, 0.2, 0.2]"), ConfigError);
  EXPECT_THROW(make("class_ids: [1, 2, 1]"), ConfigError);
  EXPECT_THROW(make("class_ids: []"), ConfigError);
  EXPECT_THROW(make("image_format: bmp"), ConfigError);
  EXPECT_NO_THROW(make("split: [1.0, 0.0, 0.0]"));
}
