// The `apriltag` detector's tracking mode (track: true): a marker found in its predicted region
// with the corners of a full-frame search; a decode that disagrees with the prediction dropped,
// never relabelled; the full-frame search where the prediction asks for one or a predicted
// marker is missed; and on a simulated flight through the whole runtime (the poses flowing back
// to the detector), poses as accurate as the full-frame search's, most frames tracked, and two
// runs byte-identical.

#include <gtest/gtest.h>

#include <iostream>
#include <memory>
#include <regex>
#include <string>

#include "region_search.hpp"
#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_renderer.hpp"
#include "yolotag/common/csv.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"
#include "yolotag/testkit.hpp"
#include "yolotag/testkit_run.hpp"
#include "yolotag_eval/evaluate.hpp"
#include "yolotag_eval/trajectory_io.hpp"

using namespace yolotag;
using yolotag::testkit::HarnessOptions;
using yolotag::testkit::PluginHarness;

namespace {

CameraModel bebop() {
  return CameraModel(856, 480, cv::Matx33d(537.292878, 0, 427.331854, 0, 527.000348, 240.226888, 0, 0, 1),
                     std::array<double, 5>{0, 0, 0, 0, 0});
}

// Marker `id` at the world origin facing +z, seen from 1 m straight in front (optical z = -world z).
struct Scene {
  CameraModel camera = bebop();
  LandmarkMap map;
  Frame frame;
  explicit Scene(int id) : map({landmark(id)}) {
    Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
    world_from_camera.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    world_from_camera.translation() = Eigen::Vector3d(0.1, 0.05, 1.0);
    apriltag::TagRenderer renderer(camera);
    frame.image = renderer.render(map, "tag36h11", world_from_camera);
  }
  static Landmark landmark(int id) {
    Landmark lm;
    lm.id = id;
    lm.size = 0.2;
    return lm;
  }
  HarnessOptions options() const {
    HarnessOptions o;
    o.camera = std::make_shared<CameraModel>(camera);
    o.map = std::make_shared<LandmarkMap>(map);
    return o;
  }
};

// A prediction of marker `id` where `seen` is, its region the corners' box grown by 30 px.
MarkerPrediction predicted(int id, const Detection& seen, const CameraModel& camera) {
  MarkerPrediction p;
  p.full_search = false;
  PredictedMarker m;
  m.id = id;
  m.corners = seen.corners;
  m.radius_px = 30;
  m.region = cv::Rect(cv::Point(int(seen.box.x) - 30, int(seen.box.y) - 30),
                      cv::Point(int(seen.box.br().x) + 31, int(seen.box.br().y) + 31)) &
             cv::Rect(0, 0, camera.width(), camera.height());
  p.markers.push_back(m);
  return p;
}

// Rendering is costly (a renderer casts rays per sub-sample): one scene for the whole test.
const Scene& scene() {
  static const Scene s(3);
  return s;
}

std::vector<Detection> tracked(PluginHarness& h, const Frame& f, const MarkerPrediction& p) {
  return dynamic_cast<Detector&>(h.stage()).detect_with_prediction(f, p);
}

}  // namespace

TEST(AprilTagTracking, AMarkerInItsPredictedRegionIsFoundWithTheFullFramesCorners) {
  const Scene& s = scene();
  PluginHarness h("plugin: apriltag\ndecimate: 1\ntrack: true\ntrack_full_on_miss: false", PluginKind::kDetector,
                  s.options());
  const auto full = h.detect(s.frame);
  ASSERT_EQ(full.size(), 1u);
  const auto in_region = tracked(h, s.frame, predicted(3, full[0], s.camera));
  ASSERT_EQ(in_region.size(), 1u);
  EXPECT_EQ(in_region[0].id, 3);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(in_region[0].corners[k].x, full[0].corners[k].x, 0.05) << k;
    EXPECT_NEAR(in_region[0].corners[k].y, full[0].corners[k].y, 0.05) << k;
  }
}

TEST(AprilTagTracking, ADecodeThatDisagreesWithThePredictionIsDropped) {
  const Scene& s = scene();
  PluginHarness h("plugin: apriltag\ndecimate: 1\ntrack: true\ntrack_full_on_miss: false", PluginKind::kDetector,
                  s.options());
  const auto full = h.detect(s.frame);
  ASSERT_EQ(full.size(), 1u);
  // Marker 7 predicted exactly where marker 3 is: 3 decodes there, and is not reported as 7 (nor as 3).
  EXPECT_TRUE(tracked(h, s.frame, predicted(7, full[0], s.camera)).empty());
  // The rule itself: the right id outside its region disagrees too.
  MarkerPrediction elsewhere = predicted(3, full[0], s.camera);
  elsewhere.markers[0].region.x += 200;
  EXPECT_FALSE(apriltag::agrees_with_prediction(3, full[0].corners, elsewhere));
  EXPECT_TRUE(apriltag::agrees_with_prediction(3, full[0].corners, predicted(3, full[0], s.camera)));
  EXPECT_FALSE(apriltag::agrees_with_prediction(7, full[0].corners, predicted(3, full[0], s.camera)));
}

TEST(AprilTagTracking, AMissedMarkerOrAFullSearchPredictionSearchesTheWholeFrame) {
  const Scene& s = scene();
  PluginHarness h("plugin: apriltag\ndecimate: 1\ntrack: true", PluginKind::kDetector, s.options());
  const auto full = h.detect(s.frame);
  ASSERT_EQ(full.size(), 1u);
  // 7 predicted and not found: the whole frame is searched, and marker 3 is reported as itself.
  const auto after_miss = tracked(h, s.frame, predicted(7, full[0], s.camera));
  ASSERT_EQ(after_miss.size(), 1u);
  EXPECT_EQ(after_miss[0].id, 3);
  MarkerPrediction none;  // full_search by default: start, loss, marker at the border
  const auto whole = tracked(h, s.frame, none);
  ASSERT_EQ(whole.size(), 1u);
  EXPECT_EQ(whole[0].id, 3);
}

TEST(AprilTagTracking, TrackNeedsTheCameraAndTheMap) {
  try {
    PluginHarness h("plugin: apriltag\ntrack: true", PluginKind::kDetector);
    FAIL() << "track: true without camera and map was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("track"), std::string::npos) << e.what();
  }
}

TEST(AprilTagTracking, ATagStandard41h12InATightPredictedRegionIsFound) {
  // tagStandard41h12's outer data ring lies up to 2/5 of the square's side outside it, past the
  // quiet zone the prediction's region holds (1/4, enough for tag36h11's 1/8): the detector
  // searches that much further. A pose known to a tenth of a millimetre gives regions barely
  // larger than the square and its quiet zone.
  const CameraModel camera = bebop();
  const LandmarkMap map({Scene::landmark(1500)});
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  world_from_camera.translation() = Eigen::Vector3d(0.1, 0.05, 1.0);
  Frame frame;
  frame.image = apriltag::TagRenderer(camera).render(map, "tagStandard41h12", world_from_camera);
  MotionState motion;
  motion.pose.valid = true;
  motion.pose.world_from_body = world_from_camera;
  PredictionOptions tight;
  tight.position_sigma = 1e-4;
  tight.angle_sigma = 1e-4;
  tight.margin_px = 1.0;
  const MarkerPrediction p = predict_markers(motion, 0.0, camera, map, Eigen::Isometry3d::Identity(), tight);
  ASSERT_EQ(p.markers.size(), 1u);
  ASSERT_FALSE(p.full_search);

  HarnessOptions o;
  o.camera = std::make_shared<CameraModel>(camera);
  o.map = std::make_shared<LandmarkMap>(map);
  PluginHarness h("plugin: apriltag\nfamily: tagStandard41h12\ndecimate: 1\ntrack: true\ntrack_full_on_miss: false",
                  PluginKind::kDetector, o);
  const auto found = tracked(h, frame, p);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].id, 1500);
  // Its region alone cuts the code: libapriltag in that crop finds nothing.
  const cv::Mat grey = frame.image;
  PluginHarness plain("plugin: apriltag\nfamily: tagStandard41h12\ndecimate: 1", PluginKind::kDetector, o);
  Frame cut;
  cut.image = cv::Mat(grey.size(), grey.type(), cv::Scalar(110));
  grey(p.markers[0].region).copyTo(cut.image(p.markers[0].region));
  EXPECT_TRUE(plain.detect(cut).empty());
  EXPECT_DOUBLE_EQ(apriltag::code_reach_beyond_tag36h11("tag36h11"), 0.0);
  EXPECT_DOUBLE_EQ(apriltag::code_reach_beyond_tag36h11("tagStandard41h12"), 0.4 - 0.125);
}

TEST(AprilTagTracking, SearchRegionsMergeOverlappingRegions) {
  MarkerPrediction p;
  p.full_search = false;
  for (auto [id, r] : {std::pair{1, cv::Rect(0, 0, 10, 10)}, std::pair{2, cv::Rect(50, 50, 10, 10)},
                       std::pair{3, cv::Rect(5, 5, 10, 10)}, std::pair{4, cv::Rect(14, 14, 40, 40)}}) {
    PredictedMarker m;
    m.id = id;
    m.region = r;
    p.markers.push_back(m);
  }
  // 1 and 3 overlap; their union reaches 4, whose union reaches 2: one crop.
  const auto regions = apriltag::search_regions(p, 0.0, cv::Size(856, 480));
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_EQ(regions[0], cv::Rect(0, 0, 60, 60));
  p.markers.pop_back();
  EXPECT_EQ(apriltag::search_regions(p, 0.0, cv::Size(856, 480)).size(), 2u);
}

// ---- a simulated flight through the whole runtime ------------------------------------------

namespace {

struct FlightResult {
  std::string csv;
  double ate_m = 0;
  int valid = 0, frames = 0;
  std::string detector_log;  // what the detector printed at close (tracking counts)
};

FlightResult fly(bool track, const std::string& name) {
  static PluginRegistry registry = [] {
    PluginRegistry r;
    r.scan(PluginRegistry::search_path({}));
    return r;
  }();
  const std::filesystem::path out = std::filesystem::current_path() / "tmp" / ("tracking_" + name + ".csv");
  std::filesystem::create_directories(out.parent_path());
  const std::string yaml =
      "camera: {calibration: config/bebop2_camera.yaml, mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}}\n"
      "map: config/lab_wall_map.yaml\n"
      "source: {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 11, duration_s: 3, color: false}\n"
      "detector: {plugin: apriltag, decimate: 1, threads: 1, track: " + std::string(track ? "true" : "false") + "}\n"
      "solver: {plugin: epnp}\n"
      "filter: {plugin: kalman}\n"
      "sinks: [{plugin: csv, path: " + out.string() + "}]\n";
  const PipelineConfig config =
      load_pipeline_text(yaml, "tracking.yaml", std::filesystem::path(YOLOTAG_SOURCE_DIR) / "pipelines", {}, registry);
  const testkit::CapturedRun run = testkit::run_capturing_log(config);
  EXPECT_EQ(run.stats.error, "");
  FlightResult r;
  r.detector_log = run.log;
  r.csv = common::read_text_file(out.string());
  // Scored as yolotag-eval scores it (no alignment, paired by time).
  const eval::LoadedTrajectory poses = eval::read_trajectory_file(out);
  r.frames = int(poses.estimate.size());
  r.valid = int(poses.estimate.valid_count());
  r.ate_m = r.valid > 0 ? eval::evaluate(poses.estimate, *poses.ground_truth, {}).ate_3d.rmse : 1e9;
  return r;
}

}  // namespace

TEST(AprilTagTracking, ATrackedFlightIsAsAccurateAsTheFullFrameSearch) {
  const FlightResult full = fly(false, "full");
  const FlightResult track = fly(true, "track");
  ASSERT_EQ(full.frames, 90);
  ASSERT_EQ(track.frames, 90);
  std::cout << "full frame: ATE " << full.ate_m * 1000 << " mm, " << full.valid << " valid; tracked: ATE "
            << track.ate_m * 1000 << " mm, " << track.valid << " valid\n"
            << track.detector_log;
  EXPECT_GE(full.valid, 85);
  EXPECT_GE(track.valid, full.valid - 1);
  EXPECT_LE(track.ate_m, full.ate_m + 0.001);
  // Most frames were searched in the predicted regions only (the rest: the start, markers at
  // the border, a missed marker).
  std::smatch m;
  const std::regex counts(R"(tracking: (\d+) frames searched in the predicted regions)");
  ASSERT_TRUE(std::regex_search(track.detector_log, m, counts)) << track.detector_log;
  EXPECT_GE(std::stoi(m[1]), 70) << track.detector_log;
  // The poses flow back in lockstep (offline source): a second run is byte-identical.
  EXPECT_EQ(fly(true, "track_again").csv, track.csv);
}
