// The shipped class-agnostic model (models/yolotag_agnostic.onnx: one class, a marker of one of
// four families; family and id from decoding) through the plugin at its sidecar's operating
// point (448x256, each family its threshold) on fixed frames rendered exactly (yolotag_tag_render):
// markers of ids 300-307, which no map of the lab has, turned in their plane over 0-360 deg,
// tilted, and small. Its ids come from decoding (libapriltag in the region, else the code read
// through the network's corners), so every detection must carry a right id with its corners in
// the tag's own order; the recall thresholds are what this model meets on these frames
// (docs/model.md) less one, not the goals.
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/tag_renderer.hpp"
#include "yolotag/camera_model.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/testkit.hpp"

using yolotag::CameraModel;
using yolotag::Detection;
using yolotag::Landmark;
using yolotag::LandmarkMap;
using yolotag::PluginKind;
using yolotag::testkit::PluginHarness;

namespace {

// What the shipped model (the one-class run's iteration 7,000) finds on these frames, less one:
// it found 16 of 16, 24 of 24, 8 of 8 and 8 of 8 (tag25h9).
constexpr int kRotatedMin = 15, kTiltedMin = 23, kSmallMin = 7, kFamilyMin = 7;
// Markers cut by the image edge: it found 6 of 12 (docs/model.md), the other 6 had a whole edge
// outside the image.
constexpr int kCutMin = 5;

// The sidecar's operating point (input 448x256, each family's threshold: family_conf, else conf).
const std::string kOperatingPoint = "\nthreads: 2";

const std::string kModel =
    std::string(YOLOTAG_SOURCE_DIR) + "/plugins/detectors/yolov8/models/yolotag_agnostic.onnx";

CameraModel camera() {
  const cv::Matx33d k(537.292878, 0, 427.331854, 0, 527.000348, 240.226888, 0, 0, 1);
  return CameraModel(856, 480, k, {0, 0, 0, 0, 0});
}

// A row-major grid of markers of ids first.. on the plane z = 0, each turned in its plane.
LandmarkMap grid(int first, int cols, int rows, double size, double pitch, double rot0_deg, double rot_step_deg,
                 const std::string& family = "tag36h11") {
  std::vector<Landmark> v;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int i = r * cols + c;
      Landmark lm;
      lm.id = first + i;
      lm.size = size;
      lm.world_from_marker.linear() =
          Eigen::AngleAxisd((rot0_deg + rot_step_deg * i) * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      lm.world_from_marker.translation() = Eigen::Vector3d((c - (cols - 1) / 2.0) * pitch, ((rows - 1) / 2.0 - r) * pitch, 0);
      v.push_back(lm);
    }
  return LandmarkMap(v, family);
}

// Camera looking at the origin down -z from `distance`, turned by tilt about x and pan about y.
Eigen::Isometry3d view(double distance, double tilt_deg, double pan_deg) {
  Eigen::Matrix3d facing;
  facing << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(pan_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = turn * facing;
  pose.translation() = turn * Eigen::Vector3d(0, 0, distance);
  return pose;
}

struct Result {
  int markers = 0, right = 0, wrong = 0;
  double worst_corner_px = 0;
  std::set<int> right_ids;
};

// A detection is right when its id is a marker of the map and its corners, index by index,
// lie within 2 px of that marker's projected corners (a wrong rotation is a marker side off).
// defocus_sigma_px > 0: the frame blurred by a Gaussian of that sigma first.
Result run(PluginHarness& h, const LandmarkMap& map, const Eigen::Isometry3d& world_from_camera,
           const std::string& family = "tag36h11", double defocus_sigma_px = 0.0) {
  static const yolotag::apriltag::TagRenderer renderer(camera());
  const CameraModel cam = camera();
  yolotag::Frame f;
  cv::Mat grey = renderer.render(map, family, world_from_camera);
  if (defocus_sigma_px > 0) cv::GaussianBlur(grey, grey, cv::Size(), defocus_sigma_px);
  cv::cvtColor(grey, f.image, cv::COLOR_GRAY2BGR);
  Result r;
  r.markers = static_cast<int>(map.size());
  std::map<int, bool> seen;
  for (const Detection& d : h.detect(f)) {
    const Landmark* lm = map.find(d.id);
    bool ok = lm != nullptr && !seen[d.id];
    double worst = 0;
    if (lm) {
      const auto w = lm->world_corners();
      for (int k = 0; k < 4; ++k) {
        cv::Point2d px;
        EXPECT_TRUE(cam.project(world_from_camera.inverse() * w[k], &px));
        worst = std::max(worst, std::hypot(d.corners[k].x - px.x, d.corners[k].y - px.y));
      }
      ok = ok && worst < 2.0;
    }
    if (ok) {
      seen[d.id] = true;
      ++r.right;
      r.right_ids.insert(d.id);
      r.worst_corner_px = std::max(r.worst_corner_px, worst);
    } else {
      ++r.wrong;
      ADD_FAILURE() << "detection id " << d.id << " corner error " << worst << " px";
    }
  }
  return r;
}

PluginHarness& harness() {
  static PluginHarness h("plugin: yolov8\nmodel: " + kModel + kOperatingPoint, PluginKind::kDetector);
  return h;
}

TEST(Yolov8Agnostic, FindsMarkersOfIdsItNeverSawAtEveryInPlaneRotation) {
  // 16 markers of ids 300-315, turned 0, 22.5, ..., 337.5 deg, ~60 px, seen face-on.
  Result all;
  for (int half = 0; half < 2; ++half) {
    const Result r = run(harness(), grid(300 + 8 * half, 4, 2, 0.16, 0.34, 22.5 * half, 45.0), view(1.4, 0, 0));
    all.markers += r.markers, all.right += r.right, all.wrong += r.wrong;
    all.worst_corner_px = std::max(all.worst_corner_px, r.worst_corner_px);
  }
  std::printf("rotations: %d of %d found, %d wrong, worst corner %.2f px\n", all.right, all.markers, all.wrong,
              all.worst_corner_px);
  EXPECT_EQ(all.wrong, 0);
  EXPECT_GE(all.right, kRotatedMin);
}

TEST(Yolov8Agnostic, FindsTiltedMarkers) {
  Result all;
  for (const auto& [tilt, pan] : std::vector<std::pair<double, double>>{{45, 0}, {0, 50}, {40, 40}}) {
    const Result r = run(harness(), grid(300, 4, 2, 0.16, 0.34, 10, 45.0), view(1.5, tilt, pan));
    std::printf("tilt %.0f pan %.0f: %d of %d found, %d wrong\n", tilt, pan, r.right, r.markers, r.wrong);
    all.markers += r.markers, all.right += r.right, all.wrong += r.wrong;
  }
  EXPECT_EQ(all.wrong, 0);
  EXPECT_GE(all.right, kTiltedMin);
}

TEST(Yolov8Agnostic, FindsSmallMarkers) {
  // ~22 px markers (0.06 m at 1.45 m).
  const Result r = run(harness(), grid(300, 4, 2, 0.06, 0.2, 15, 45.0), view(1.45, 0, 0));
  std::printf("small: %d of %d found, %d wrong\n", r.right, r.markers, r.wrong);
  EXPECT_EQ(r.wrong, 0);
  EXPECT_GE(r.right, kSmallMin);
}

TEST(Yolov8Agnostic, FindsMarkersCutByTheImageEdgeWithTheirHiddenCornersPlaced) {
  // The camera moved so that the right column (and in the last view the top row) runs out of
  // the image, as a drone's markers do entering or leaving the view. A marker cut by the edge
  // is kept where the visible parts of its four edges place its corners, also those outside
  // the image: within 2 px of the truth (run() checks every detection's corners; the network's
  // own corners there are 10-17 px off). In the last view the top row's top edges lie wholly
  // outside, where no line places the corners, and the right column's network corners are
  // further off than the search: none is found there, and nothing wrong may be reported.
  const LandmarkMap map = grid(300, 4, 2, 0.16, 0.34, 10, 45.0);
  const CameraModel cam = camera();
  int cut_markers = 0, cut_found = 0, wrong = 0;
  for (const Eigen::Vector3d& shift : {Eigen::Vector3d(-0.52, -0.30, 0), Eigen::Vector3d(-0.53, -0.35, 0),
                                       Eigen::Vector3d(-0.54, -0.36, 0), Eigen::Vector3d(-0.56, -0.43, 0)}) {
    Eigen::Isometry3d pose = view(1.4, 0, 0);
    pose.translation() += shift;
    std::set<int> cut;
    for (const Landmark& lm : map.landmarks()) {
      int outside = 0;
      for (const Eigen::Vector3d& w : lm.world_corners()) {
        cv::Point2d px;
        ASSERT_TRUE(cam.project(pose.inverse() * w, &px));
        outside += px.x < -0.5 || px.y < -0.5 || px.x > cam.width() - 0.5 || px.y > cam.height() - 0.5;
      }
      if (outside > 0 && outside < 4) cut.insert(lm.id);
    }
    const Result r = run(harness(), map, pose);
    int found = 0;
    for (int id : cut) found += r.right_ids.count(id) ? 1 : 0;
    std::printf("camera moved by (%.2f, %.2f) m: %d of %zu cut markers found; all markers %d of %d, %d wrong, worst "
                "corner %.2f px\n", shift.x(), shift.y(), found, cut.size(), r.right, r.markers, r.wrong,
                r.worst_corner_px);
    cut_markers += static_cast<int>(cut.size());
    cut_found += found;
    wrong += r.wrong;
  }
  ASSERT_EQ(cut_markers, 12);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(cut_found, kCutMin);
}

TEST(Yolov8Agnostic, ReadsDefocusedMarkersTheBitReadRejects) {
  // Defocus at the edge of what reads: ~31 px markers at sigma 2 px, ~38 px at 2.5 px. With
  // soft_read: false (the code read bit by bit through the refined corners only) 3 of 8 read in
  // each, by default (soft decision, then the corners fitted to the marker's blurred image) 4;
  // every marker either reads with its right id and corners within 2 px or is not reported.
  PluginHarness& soft = harness();
  PluginHarness bit("plugin: yolov8\nmodel: " + kModel + "\nsoft_read: false" + kOperatingPoint, PluginKind::kDetector);
  int n_soft = 0, n_bit = 0, wrong = 0;
  for (const auto& [size, sigma] : std::vector<std::pair<double, double>>{{0.08, 2.0}, {0.10, 2.5}}) {
    const LandmarkMap m = grid(300, 4, 2, size, 0.3, 15, 45.0);
    const Result rs = run(soft, m, view(1.4, 0, 0), "tag36h11", sigma);
    const Result rb = run(bit, m, view(1.4, 0, 0), "tag36h11", sigma);
    std::printf("markers %.2f m, defocus sigma %.1f px: soft read %d, bit read %d of %d\n", size, sigma, rs.right,
                rb.right, rs.markers);
    std::printf("  worst corner: %.2f px (soft), %.2f px (bit)\n", rs.worst_corner_px, rb.worst_corner_px);
    n_soft += rs.right, n_bit += rb.right, wrong += rs.wrong + rb.wrong;
    for (int id : rb.right_ids) EXPECT_TRUE(rs.right_ids.count(id)) << "id " << id << " read bit by bit, not softly";
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(n_soft, n_bit);
}

TEST(Yolov8Agnostic, ReadsMoreBlurredMarkersAgainstTheMapsIdsAndNoOtherIdAsOneOfThem) {
  // Defocus past what the whole code book reads: with read_map_codes the map's ids are read
  // again (bit by bit with more errors, then softly, then the corners fitted), so more markers
  // of the map come out, each with its right id and corners within 2 px. The map holds only half
  // the frame's ids (300-303): the other half (304-307) must come out with their own ids from the
  // whole code book or not at all, never as one of the map's. Measured: the map's ids 4, 4, 2, 3
  // of 4 with read_map_codes against 2, 2, 0, 0 without; the others 2, 2, 0, 0 both ways.
  int n_map = 0, n_without = 0, wrong = 0;
  for (const auto& [size, sigma] :
       std::vector<std::pair<double, double>>{{0.08, 2.0}, {0.10, 2.5}, {0.10, 3.0}, {0.12, 3.5}}) {
    const LandmarkMap frame_markers = grid(300, 4, 2, size, 0.3, 15, 45.0);
    yolotag::testkit::HarnessOptions o;
    o.map = std::make_shared<const LandmarkMap>(
        std::vector<Landmark>(frame_markers.landmarks().begin(), frame_markers.landmarks().begin() + 4), "tag36h11");
    PluginHarness with_map("plugin: yolov8\nmodel: " + kModel + "\nread_map_codes: true" + kOperatingPoint,
                           PluginKind::kDetector, o);
    PluginHarness without("plugin: yolov8\nmodel: " + kModel + kOperatingPoint, PluginKind::kDetector, o);
    const Result rm = run(with_map, frame_markers, view(1.4, 0, 0), "tag36h11", sigma);
    const Result rw = run(without, frame_markers, view(1.4, 0, 0), "tag36h11", sigma);
    std::set<int> others_with, others_without;
    for (int id : rm.right_ids) {
      if (id < 304) ++n_map;
      else others_with.insert(id);
    }
    for (int id : rw.right_ids) {
      if (id < 304) ++n_without;
      else others_without.insert(id);
    }
    std::printf("markers %.2f m, defocus sigma %.1f px: the map's ids read with read_map_codes %d, without %d "
                "(running totals, 4 per frame); other ids %zu / %zu; worst corner %.2f px\n",
                size, sigma, n_map, n_without, others_with.size(), others_without.size(), rm.worst_corner_px);
    for (int id : rw.right_ids) EXPECT_TRUE(rm.right_ids.count(id)) << "id " << id << " read only without the map";
    EXPECT_EQ(others_with, others_without) << "ids outside the map read differently with read_map_codes";
    wrong += rm.wrong + rw.wrong;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(n_map, n_without);
}

TEST(Yolov8Agnostic, ReadsMarkersBlurredPastTheSoftReadWithTheBlurredRead) {
  // The map test's frames, without a map: with blurred_read the code is read by likelihood over
  // the whole code book where no sampling read holds, so more of the eight ids (300-307, none of
  // them the lab's) come out, each with its right id and corners within 2 px, and every marker the
  // default reads is read too. Measured: 8, 8, 8, 8 of 8 against 4, 4, 0, 0.
  PluginHarness& plain = harness();
  PluginHarness blurred("plugin: yolov8\nmodel: " + kModel + "\nblurred_read: true" + kOperatingPoint,
                        PluginKind::kDetector);
  int n_blurred = 0, n_plain = 0, wrong = 0;
  for (const auto& [size, sigma] :
       std::vector<std::pair<double, double>>{{0.08, 2.0}, {0.10, 2.5}, {0.10, 3.0}, {0.12, 3.5}}) {
    const LandmarkMap m = grid(300, 4, 2, size, 0.3, 15, 45.0);
    const Result rb = run(blurred, m, view(1.4, 0, 0), "tag36h11", sigma);
    const Result rp = run(plain, m, view(1.4, 0, 0), "tag36h11", sigma);
    std::printf("markers %.2f m, defocus sigma %.1f px: blurred read %d, default %d of %d; worst corner %.2f px\n", size,
                sigma, rb.right, rp.right, rb.markers, rb.worst_corner_px);
    for (int id : rp.right_ids) EXPECT_TRUE(rb.right_ids.count(id)) << "id " << id << " read only without the blurred read";
    n_blurred += rb.right, n_plain += rp.right, wrong += rb.wrong + rp.wrong;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(n_blurred, n_plain + 16);
}

TEST(Yolov8Agnostic, CandidatesExaminedInParallelGiveTheSerialDetections) {
  // The network's candidates are decoded, refined and read on the plugin's threads at once
  // (each with its own libapriltag decoder): the detections must be those of one thread, in
  // the same order, on frames where every path runs (sharp markers libapriltag decodes, blurred
  // ones read softly or against the map's ids and fitted, markers cut by the edge). cv::
  // setNumThreads is process-wide, so the network runs on the same threads for both: only the
  // plugin's own examination differs.
  const LandmarkMap markers = grid(300, 4, 2, 0.10, 0.3, 15, 45.0);
  yolotag::testkit::HarnessOptions o;
  o.map = std::make_shared<const LandmarkMap>(
      std::vector<Landmark>(markers.landmarks().begin(), markers.landmarks().begin() + 4), "tag36h11");
  PluginHarness parallel("plugin: yolov8\nmodel: " + kModel + "\nread_map_codes: true\nthreads: 2",
                         PluginKind::kDetector, o);
  PluginHarness serial("plugin: yolov8\nmodel: " + kModel + "\nread_map_codes: true\nthreads: 1",
                       PluginKind::kDetector, o);
  static const yolotag::apriltag::TagRenderer renderer(camera());
  Eigen::Isometry3d cut_view = view(1.4, 0, 0);
  cut_view.translation() += Eigen::Vector3d(-0.64, -0.44, 0);
  int cut = 0;
  for (const Landmark& lm : markers.landmarks()) {
    int outside = 0;
    for (const Eigen::Vector3d& w : lm.world_corners()) {
      cv::Point2d px;
      ASSERT_TRUE(camera().project(cut_view.inverse() * w, &px));
      outside += px.x < -0.5 || px.y < -0.5 || px.x > camera().width() - 0.5 || px.y > camera().height() - 0.5;
    }
    cut += outside > 0 && outside < 4;
  }
  ASSERT_GT(cut, 0) << "the last view cuts no marker";
  std::printf("the last view cuts %d markers by the image edge\n", cut);
  cv::setNumThreads(2);  // the serial harness's configure set 1
  std::size_t compared = 0;
  for (const auto& [pose, sigma] : std::vector<std::pair<Eigen::Isometry3d, double>>{
           {view(1.4, 0, 0), 0.0}, {view(1.4, 0, 0), 2.0}, {view(1.4, 0, 0), 3.0}, {view(1.5, 40, 30), 1.5},
           {cut_view, 0.0}}) {
    yolotag::Frame f;
    cv::Mat grey = renderer.render(markers, "tag36h11", pose);
    if (sigma > 0) cv::GaussianBlur(grey, grey, cv::Size(), sigma);
    cv::cvtColor(grey, f.image, cv::COLOR_GRAY2BGR);
    const std::vector<Detection> a = parallel.detect(f);
    const std::vector<Detection> b = serial.detect(f);
    std::printf("defocus %.1f px: %zu detections on 2 threads, %zu on 1\n", sigma, a.size(), b.size());
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].id, b[i].id) << "detection " << i;
      EXPECT_EQ(a[i].confidence, b[i].confidence) << "detection " << i;
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(a[i].corners[k].x, b[i].corners[k].x) << "detection " << i << " corner " << k;
        EXPECT_EQ(a[i].corners[k].y, b[i].corners[k].y) << "detection " << i << " corner " << k;
      }
    }
    compared += a.size();
  }
  EXPECT_GE(compared, 20u);  // the frames hold 40 markers; most are found
}

TEST(Yolov8Agnostic, TheConfiguredFamilyDecidesWhatIsKept) {
  // tag25h9 markers: found as tag25h9, and nothing of them reported when tag36h11 is asked for.
  PluginHarness h25("plugin: yolov8\nmodel: " + kModel + "\nfamily: tag25h9" + kOperatingPoint, PluginKind::kDetector);
  const LandmarkMap m = grid(10, 4, 2, 0.16, 0.34, 30, 45.0, "tag25h9");
  const Result r = run(h25, m, view(1.4, 0, 0), "tag25h9");
  std::printf("tag25h9: %d of %d found, %d wrong\n", r.right, r.markers, r.wrong);
  EXPECT_EQ(r.wrong, 0);
  EXPECT_GE(r.right, kFamilyMin);
  static const yolotag::apriltag::TagRenderer renderer(camera());
  yolotag::Frame f;
  cv::cvtColor(renderer.render(m, "tag25h9", view(1.4, 0, 0)), f.image, cv::COLOR_GRAY2BGR);
  EXPECT_TRUE(harness().detect(f).empty());
}

TEST(Yolov8Agnostic, RefusesAFamilyTheModelDoesNotFind) {
  EXPECT_THROW(PluginHarness("plugin: yolov8\nmodel: " + kModel + "\nfamily: tagCircle21h7", PluginKind::kDetector),
               yolotag::ConfigError);
  EXPECT_THROW(PluginHarness("plugin: yolov8\nmodel: " + kModel + "\ncorners: box", PluginKind::kDetector),
               yolotag::ConfigError);
  // tag16h5 has no default soft-read limits: one limit alone is refused, naming the other.
  try {
    PluginHarness("plugin: yolov8\nmodel: " + kModel + "\nfamily: tag16h5\nsoft_max_distance: 1.0", PluginKind::kDetector);
    ADD_FAILURE() << "one soft-read limit for tag16h5 was accepted";
  } catch (const yolotag::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("soft_min_gap"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(PluginHarness("plugin: yolov8\nmodel: " + kModel +
                                    "\nfamily: tag16h5\nsoft_max_distance: 1.0\nsoft_min_gap: 3.0",
                                PluginKind::kDetector));
}

}  // namespace
