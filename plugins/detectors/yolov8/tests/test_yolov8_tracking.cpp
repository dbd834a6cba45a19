// The `yolov8` detector's tracking mode (track: true) with the shipped lab model, on frames of
// the lab wall rendered exactly (yolotag_tag_render) and predictions made by the SDK from the
// camera's true pose: a marker confirmed in its region without the network; a decode that
// disagrees with the prediction dropped, never relabelled; after all markers were hidden, the
// markers found again in the first frame they are back; a marker entering the view found; and
// on a simulated flight through the whole runtime, poses as accurate as the full-frame search's.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "region_tracker.hpp"
#include "yolotag/apriltag/tag_renderer.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/marker_prediction.hpp"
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

const std::string kSource = YOLOTAG_SOURCE_DIR;

CameraModel bebop() {
  return CameraModel(856, 480, cv::Matx33d(537.292878, 0, 427.331854, 0, 527.000348, 240.226888, 0, 0, 1),
                     std::array<double, 5>{0, 0, 0, 0, 0});
}

// The camera 1.5 m in front of the lab wall (y = 6), at the markers' height, looking at it;
// `x` along the wall. Wholly in view at x = 2.3: markers 2-5; at x = 1.6: 1-4 (5 well outside).
Eigen::Isometry3d camera_at(double x) {
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.linear().col(0) = Eigen::Vector3d(1, 0, 0);   // image right: along the wall
  w.linear().col(1) = Eigen::Vector3d(0, 0, -1);  // image down
  w.linear().col(2) = Eigen::Vector3d(0, 1, 0);   // optical axis: into the wall
  w.translation() = Eigen::Vector3d(x, 4.5, 0.724);
  return w;
}

struct Lab {
  CameraModel camera = bebop();
  LandmarkMap map = LandmarkMap::load_yaml(kSource + "/pipelines/config/lab_wall_map.yaml");
  apriltag::TagRenderer renderer{camera};

  // The wall seen from x, with `rendered` (default: the map itself) on it.
  Frame frame(double x, double t, const LandmarkMap* rendered = nullptr) const {
    Frame f;
    f.t = t;
    f.image = renderer.render(rendered ? *rendered : map, "tag36h11", camera_at(x));
    return f;
  }
  // The SDK's prediction for time t from the true pose at x (taken at pose_t, standing still).
  MarkerPrediction predict(double x, double t, double pose_t) const {
    MotionState m;
    m.pose.valid = true;
    m.pose.t = pose_t;
    m.pose.world_from_body = camera_at(x);
    return predict_markers(m, t, camera, map, Eigen::Isometry3d::Identity());
  }
  HarnessOptions options() const {
    HarnessOptions o;
    o.camera = std::make_shared<CameraModel>(camera);
    o.map = std::make_shared<LandmarkMap>(map);
    return o;
  }
  // The map with the codes of markers a and b swapped (the wall as rendered; the map says otherwise).
  LandmarkMap swapped(int a, int b) const {
    std::vector<Landmark> v = map.landmarks();
    for (Landmark& lm : v) lm.id = lm.id == a ? b : lm.id == b ? a : lm.id;
    return LandmarkMap(v, "tag36h11");
  }
};

const Lab& lab() {
  static const Lab l;
  return l;
}

const std::string kTrack = "plugin: yolov8\nthreads: 2\ntrack: true\nfull_every: 1000";

std::vector<Detection> tracked(PluginHarness& h, const Frame& f, const MarkerPrediction& p) {
  return dynamic_cast<Detector&>(h.stage()).detect_with_prediction(f, p);
}

std::map<int, Detection> by_id(const std::vector<Detection>& dets) {
  std::map<int, Detection> m;
  for (const Detection& d : dets) m[d.id] = d;
  return m;
}

double corner_distance(const Detection& a, const std::array<cv::Point2d, 4>& b) {
  double worst = 0;
  for (int k = 0; k < 4; ++k) worst = std::max(worst, cv::norm(a.corners[k] - b[k]));
  return worst;
}

// What the detector printed at close (its tracking counts).
std::string close_log(PluginHarness& h) {
  std::ostringstream log;
  std::streambuf* saved = std::cerr.rdbuf(log.rdbuf());
  h.close();
  std::cerr.rdbuf(saved);
  return log.str();
}

int count_in(const std::string& log, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(pattern))) return -1;
  return std::stoi(m[1]);
}

}  // namespace

TEST(Yolov8Tracking, APredictedMarkerIsConfirmedInItsRegionWithoutTheNetwork) {
  const Lab& l = lab();
  PluginHarness h(kTrack, PluginKind::kDetector, l.options());
  const Frame f = l.frame(2.3, 0.0);
  const auto full = by_id(h.detect(f));
  for (int id = 2; id <= 5; ++id) ASSERT_EQ(full.count(id), 1u) << "the network on the whole frame misses " << id;
  // The first frame: no prediction yet (the network); the second: the regions only.
  MarkerPrediction none;
  EXPECT_EQ(by_id(tracked(h, f, none)).size(), full.size());
  const MarkerPrediction p = l.predict(2.3, 0.0, 0.0);
  const auto in_regions = by_id(tracked(h, f, p));
  for (int id = 2; id <= 5; ++id) {
    ASSERT_EQ(in_regions.count(id), 1u) << id;
    EXPECT_LT(corner_distance(in_regions.at(id), full.at(id).corners), 0.5) << id;
    EXPECT_LT(corner_distance(in_regions.at(id), p.find(id)->corners), 1.0) << id;
  }
  const std::string log = close_log(h);
  EXPECT_EQ(count_in(log, R"(tracking: (\d+) frames decoded in the predicted regions only)"), 1) << log;
  EXPECT_EQ(count_in(log, R"(the network on (\d+) frames)"), 1) << log;
}

TEST(Yolov8Tracking, ADecodeThatDisagreesWithThePredictionIsDropped) {
  const Lab& l = lab();
  PluginHarness h(kTrack, PluginKind::kDetector, l.options());
  // The wall has 3 and 4 swapped: where the map predicts 3, the code says 4, and vice versa.
  const LandmarkMap wall = l.swapped(3, 4);
  const Frame f = l.frame(2.3, 0.0, &wall);
  const MarkerPrediction p = l.predict(2.3, 0.0, 0.0);
  (void)tracked(h, f, MarkerPrediction{});  // start: the whole frame
  const auto out = by_id(tracked(h, f, p));
  // Never relabelled: no 3 where 3 is predicted, no 4 where 4 is. (The two misses run the
  // network on the whole frame, which reports each code where it really is.)
  for (int id : {3, 4}) {
    const int other = id == 3 ? 4 : 3;
    if (out.count(id)) {
      EXPECT_GT(corner_distance(out.at(id), p.find(id)->corners), 20.0) << id << " reported where it was predicted";
      EXPECT_LT(corner_distance(out.at(id), p.find(other)->corners), 1.0) << id << " not where its code is";
    }
  }
  for (int id : {2, 5}) EXPECT_EQ(out.count(id), 1u) << id;
  const std::string log = close_log(h);
  EXPECT_EQ(count_in(log, R"((\d+) decodes dropped)"), 2) << log;
  EXPECT_EQ(count_in(log, R"((\d+) a predicted marker not confirmed)"), 1) << log;
  // The rule itself (the SDK's, shared with apriltag): the right id outside its region disagrees.
  MarkerPrediction elsewhere = p;
  for (auto& m : elsewhere.markers) m.region.x += 300;
  EXPECT_FALSE(agrees_with_prediction(2, p.find(2)->corners, elsewhere));
  EXPECT_TRUE(agrees_with_prediction(2, p.find(2)->corners, p));
}

TEST(Yolov8Tracking, AfterAllMarkersWereHiddenTheyAreFoundInTheFirstFrameBack) {
  const Lab& l = lab();
  PluginHarness h(kTrack, PluginKind::kDetector, l.options());
  const Frame seen = l.frame(2.3, 0.0);
  Frame hidden;
  hidden.image = cv::Mat(seen.image.size(), seen.image.type(), cv::Scalar(110));  // everything occluded
  (void)tracked(h, seen, MarkerPrediction{});
  ASSERT_EQ(tracked(h, seen, l.predict(2.3, 0.0, 0.0)).size(), 4u);
  // Hidden for 0.2 s: the prediction still expects the markers (from the last pose, 0.2 s old).
  for (int i = 1; i <= 6; ++i) {
    hidden.t = i / 30.0;
    EXPECT_TRUE(tracked(h, hidden, l.predict(2.3, hidden.t, 0.0)).empty());
  }
  // Back, still within the prediction's reach, and back after a loss (no good prediction).
  Frame back = seen;
  back.t = 7 / 30.0;
  EXPECT_EQ(by_id(tracked(h, back, l.predict(2.3, back.t, 0.0))).size(), 4u);
  for (int i = 8; i <= 20; ++i) {
    hidden.t = i / 30.0;
    EXPECT_TRUE(tracked(h, hidden, l.predict(2.3, hidden.t, 0.0)).empty());
  }
  back.t = 21 / 30.0;
  const MarkerPrediction lost = l.predict(2.3, back.t, 0.0);
  ASSERT_TRUE(lost.full_search) << "0.7 s after the last pose";
  EXPECT_EQ(by_id(tracked(h, back, lost)).size(), 4u);
  const std::string log = close_log(h);
  // Every hidden frame whose prediction expected markers ran the network (nothing confirmed).
  EXPECT_GE(count_in(log, R"((\d+) a predicted marker not confirmed)"), 6) << log;
}

TEST(Yolov8Tracking, AMarkerEnteringTheViewIsFound) {
  const Lab& l = lab();
  PluginHarness h(kTrack, PluginKind::kDetector, l.options());
  const Frame before = l.frame(1.6, 0.0);
  const MarkerPrediction p0 = l.predict(1.6, 0.0, 0.0);
  ASSERT_EQ(p0.find(5), nullptr) << "marker 5 must start outside the view";
  (void)tracked(h, before, MarkerPrediction{});
  EXPECT_EQ(by_id(tracked(h, before, p0)).count(5), 0u);
  // The camera moved: 5 is predicted, in view, for the first time.
  const Frame after = l.frame(2.3, 1 / 30.0);
  const MarkerPrediction p1 = l.predict(2.3, 1 / 30.0, 1 / 30.0);
  ASSERT_NE(p1.find(5), nullptr);
  ASSERT_TRUE(p1.find(5)->in_view);
  EXPECT_EQ(by_id(tracked(h, after, p1)).count(5), 1u);
  const std::string log = close_log(h);
  EXPECT_EQ(count_in(log, R"((\d+) a marker entering)"), 1) << log;
}

// A marker whose predicted corner lies within the prediction's border band (in_view false: it
// may be entering or leaving) but which is whole in the image: the full-frame search decodes
// it, so tracking must too, in its clipped region, without running the network for it.
TEST(Yolov8Tracking, AMarkerPredictedAtTheBorderButWholeIsFoundInItsRegion) {
  const Lab& l = lab();
  PluginHarness h(kTrack, PluginKind::kDetector, l.options());
  // Marker 5's right edge (x = 3.275 m) 1.5 px inside the image's last column, 1.5 m away.
  const double x = 3.275 - (bebop().width() - 2.5 - 427.331854) * 1.5 / 537.292878;
  const Frame f = l.frame(x, 0.0);
  const MarkerPrediction p = l.predict(x, 0.0, 0.0);
  ASSERT_NE(p.find(5), nullptr);
  ASSERT_FALSE(p.find(5)->in_view) << "the case under test: predicted at the border";
  const auto full = by_id(h.detect(f));
  ASSERT_EQ(full.count(5), 1u) << "the whole-frame search does not find the marker at the border";
  (void)tracked(h, f, MarkerPrediction{});  // start: the whole frame
  const auto in_regions = by_id(tracked(h, f, p));
  ASSERT_EQ(in_regions.count(5), 1u) << "the border marker was not searched in its region";
  EXPECT_LT(corner_distance(in_regions.at(5), full.at(5).corners), 0.5);
  EXPECT_EQ(in_regions.size(), full.size());
  const std::string log = close_log(h);
  EXPECT_EQ(count_in(log, R"(tracking: (\d+) frames decoded in the predicted regions only)"), 1) << log;
  EXPECT_EQ(count_in(log, R"(the network on (\d+) frames)"), 1) << log;
}

TEST(Yolov8Tracking, TheNetworkRunsEveryFullEveryFrames) {
  yolov8::TrackSchedule s(3);
  MarkerPrediction p;
  p.full_search = false;
  PredictedMarker m;
  m.id = 1;
  p.markers.push_back(m);
  using Reason = yolov8::TrackSchedule::Reason;
  EXPECT_EQ(s.before_regions(p), Reason::kNoPrediction);  // never ran: the whole frame first
  yolov8::RegionResult found;
  Detection d;
  d.id = 1;
  found.confirmed.push_back(d);
  s.network_ran(p, found.confirmed);
  std::vector<Reason> seq;
  for (int i = 0; i < 6; ++i) {
    const Reason r = s.before_regions(p);
    seq.push_back(r);
    if (r == Reason::kTrack) s.tracked(p, found);
    else s.network_ran(p, found.confirmed);
  }
  EXPECT_EQ(seq, (std::vector<Reason>{Reason::kTrack, Reason::kTrack, Reason::kPeriodic, Reason::kTrack,
                                      Reason::kTrack, Reason::kPeriodic}));
  // A marker the whole frame did not find either: its misses wait for the next periodic run.
  yolov8::RegionResult missed = found;
  PredictedMarker m2;
  m2.id = 2;
  p.markers.push_back(m2);
  missed.missed.push_back(2);
  s.network_ran(p, found.confirmed);  // 2 predicted in view, not found
  EXPECT_EQ(s.after_regions(p, missed), Reason::kTrack);
  missed.confirmed.clear();  // nothing confirmed at all: the network
  EXPECT_EQ(s.after_regions(p, missed), Reason::kMiss);
}

TEST(Yolov8Tracking, TrackNeedsTheCameraAndTheMap) {
  try {
    PluginHarness h("plugin: yolov8\ntrack: true", PluginKind::kDetector);
    FAIL() << "track: true without camera and map was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("track"), std::string::npos) << e.what();
  }
}

// ---- a simulated flight through the whole runtime ------------------------------------------

namespace {

struct FlightResult {
  std::vector<eval::TrajectorySample> rows;  // one per frame
  double ate_m = 0;
  int valid = 0;
  std::string detector_log;
};

FlightResult fly(bool track) {
  static PluginRegistry registry = [] {
    PluginRegistry r;
    r.scan(PluginRegistry::search_path({}));
    return r;
  }();
  const std::filesystem::path out =
      std::filesystem::current_path() / "tmp" / (std::string("yolov8_tracking_") + (track ? "track" : "full") + ".csv");
  std::filesystem::create_directories(out.parent_path());
  const std::string yaml =
      "camera: {calibration: config/bebop2_camera.yaml, mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}}\n"
      "map: config/lab_wall_map.yaml\n"
      "source: {plugin: sim, trajectory: spiral_eight, preset: paper, seed: 11, duration_s: 3}\n"
      "detector: {plugin: yolov8, threads: 2, track: " + std::string(track ? "true" : "false") + "}\n"
      "solver: {plugin: epnp}\n"
      "filter: {plugin: kalman}\n"
      "sinks: [{plugin: csv, path: " + out.string() + "}]\n";
  const PipelineConfig config = load_pipeline_text(yaml, "tracking.yaml", kSource + "/pipelines", {}, registry);
  const testkit::CapturedRun run = testkit::run_capturing_log(config);
  EXPECT_EQ(run.stats.error, "");
  FlightResult r;
  r.detector_log = run.log;
  // Scored as yolotag-eval scores it (no alignment, paired by time).
  const eval::LoadedTrajectory poses = eval::read_trajectory_file(out);
  r.rows = poses.estimate.samples;
  r.valid = int(poses.estimate.valid_count());
  r.ate_m = r.valid > 0 ? eval::evaluate(poses.estimate, *poses.ground_truth, {}).ate_3d.rmse : 1e9;
  return r;
}

}  // namespace

TEST(Yolov8Tracking, ATrackedFlightGivesTheFullFrameSearchsPoses) {
  const FlightResult full = fly(false);
  const FlightResult track = fly(true);
  ASSERT_EQ(full.rows.size(), 90u);
  ASSERT_EQ(track.rows.size(), 90u);
  std::cout << "full frame: ATE " << full.ate_m * 1000 << " mm, " << full.valid << " valid; tracked: ATE "
            << track.ate_m * 1000 << " mm, " << track.valid << " valid\n"
            << track.detector_log;
  EXPECT_GE(full.valid, 85);
  EXPECT_GE(track.valid, full.valid - 1);
  EXPECT_LE(track.ate_m, full.ate_m + 0.001);
  // Frame by frame, where both have a pose: the same pose within 2 cm, 5 mm RMS (the two
  // differ where a marker's corners came from another path: libapriltag in another crop, or
  // the refined corners; the filter carries such a difference over a few frames).
  int both = 0;
  double sum2 = 0;
  for (std::size_t i = 0; i < 90; ++i) {
    if (!full.rows[i].valid || !track.rows[i].valid) continue;
    ++both;
    const double d = (full.rows[i].position - track.rows[i].position).norm();
    EXPECT_LT(d, 0.02) << "frame " << i;
    sum2 += d * d;
  }
  ASSERT_GE(both, 80);
  std::cout << "pose difference RMS " << 1000 * std::sqrt(sum2 / both) << " mm over " << both << " frames\n";
  EXPECT_LT(std::sqrt(sum2 / both), 0.005);
  // Most frames were decoded in the predicted regions only (the network every 10th frame, at
  // the start, where a marker entered or was not confirmed).
  const int regions_only = count_in(track.detector_log, R"(tracking: (\d+) frames decoded in the predicted regions only)");
  EXPECT_GE(regions_only, 45) << track.detector_log;
}
