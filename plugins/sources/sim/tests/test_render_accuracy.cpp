// Rendered markers land where the camera model projects them.
//
// The sim source (clean preset) renders frames; libapriltag, linked directly, detects the
// markers in them. Its corners are mapped to the framework's convention:
//   * order: libapriltag lists corners counter-clockwise as seen in the image starting at the
//     bottom-left of the upright tag, so TL = p[3], TR = p[2], BR = p[1], BL = p[0];
//   * pixel centres: libapriltag puts the centre of pixel (0, 0) at (0.5, 0.5), the framework
//     (OpenCV) at (0, 0), so x_framework = x_apriltag - 0.5.
// libapriltag's own corner estimate is quantised (its edge refinement samples whole pixels),
// about 0.15-0.25 px on ideal images, so it checks ids, order and bias; the 0.1 px check
// refines each black-square edge from libapriltag's corners by area sums across the edge
// (exact for area-sampled straight edges) and intersects the four lines.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

#include "lens.hpp"
#include "marker_texture.hpp"
#include "tag_family.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;

namespace {

const char* kDir = YOLOTAG_SOURCE_DIR "/pipelines/config/";

testkit::HarnessOptions lab() {
  testkit::HarnessOptions o;
  o.camera = std::make_shared<CameraModel>(CameraModel::load_yaml(std::string(kDir) + "bebop2_camera.yaml"));
  o.map = std::make_shared<LandmarkMap>(LandmarkMap::load_yaml(std::string(kDir) + "lab_wall_map.yaml"));
  Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
  link.translation() = Eigen::Vector3d(0.09, 0, 0);
  Eigen::Isometry3d opt = Eigen::Isometry3d::Identity();
  opt.linear() = link_from_optical();
  o.body_from_camera = link * opt;
  return o;
}

// The area (sum of normalised intensities) across an edge gives its position exactly when
// pixels integrate the scene over their area. vertical: scan rows; white_first: the white side
// comes first along the scan.
bool fit_edge(const cv::Mat& g, cv::Point2d a, cv::Point2d b, bool vertical, bool white_first, double* m, double* c) {
  std::vector<double> s_list, e_list;
  const double len = vertical ? std::abs(b.y - a.y) : std::abs(b.x - a.x);
  for (double s = 0.2; s <= 0.8; s += 1.0 / len) {
    const double along = vertical ? a.y + s * (b.y - a.y) : a.x + s * (b.x - a.x);
    const int k = static_cast<int>(std::lround(along));
    const double guess = vertical ? a.x + (k - a.y) / (b.y - a.y) * (b.x - a.x) : a.y + (k - a.x) / (b.x - a.x) * (b.y - a.y);
    const int i0 = static_cast<int>(std::floor(guess)) - 3, i1 = static_cast<int>(std::floor(guess)) + 4;
    if (i0 < 0 || i1 >= (vertical ? g.cols : g.rows)) return false;
    auto at = [&](int i) { return static_cast<double>(vertical ? g.at<std::uint8_t>(k, i) : g.at<std::uint8_t>(i, k)); };
    const double white = white_first ? at(i0) : at(i1), black = white_first ? at(i1) : at(i0);
    if (white - black < 40) return false;
    double sum = 0;
    for (int i = i0; i <= i1; ++i) sum += (at(i) - black) / (white - black);
    s_list.push_back(k);
    e_list.push_back(white_first ? (i0 - 0.5) + sum : (i1 + 0.5) - sum);
  }
  if (s_list.size() < 8) return false;
  const double ms = std::accumulate(s_list.begin(), s_list.end(), 0.0) / s_list.size();
  const double me = std::accumulate(e_list.begin(), e_list.end(), 0.0) / e_list.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < s_list.size(); ++i) {
    sxy += (s_list[i] - ms) * (e_list[i] - me);
    sxx += (s_list[i] - ms) * (s_list[i] - ms);
  }
  *m = sxy / sxx;
  *c = me - *m * ms;
  return true;
}

// Corners TL TR BR BL from the four edge lines (x = m y + c for left/right, y = m x + c for
// top/bottom), each edge located starting from `seed` corners.
bool refine_corners(const cv::Mat& g, const std::array<cv::Point2d, 4>& seed, std::array<cv::Point2d, 4>* out) {
  double mL, cL, mR, cR, mT, cT, mB, cB;
  if (!fit_edge(g, seed[0], seed[3], true, true, &mL, &cL) || !fit_edge(g, seed[1], seed[2], true, false, &mR, &cR) ||
      !fit_edge(g, seed[0], seed[1], false, true, &mT, &cT) || !fit_edge(g, seed[3], seed[2], false, false, &mB, &cB))
    return false;
  auto meet = [](double mv, double cv_, double mh, double ch) {
    const double y = (mh * cv_ + ch) / (1 - mh * mv);
    return cv::Point2d(mv * y + cv_, y);
  };
  *out = {meet(mL, cL, mT, cT), meet(mR, cR, mT, cT), meet(mR, cR, mB, cB), meet(mL, cL, mB, cB)};
  return true;
}

double side_px(const Detection& d) { return std::hypot(d.corners[1].x - d.corners[0].x, d.corners[1].y - d.corners[0].y); }

bool well_inside(const Detection& d, int w, int h) {
  for (const auto& c : d.corners)
    if (c.x < 4 || c.y < 4 || c.x > w - 5 || c.y > h - 5) return false;
  return d.confidence >= 1.0;
}

struct Stats {
  std::vector<double> apriltag_err, refined_err;
  cv::Point2d bias{0, 0};
  int detected = 0, expected = 0, refined = 0;
};

void check_flight(const std::string& trajectory, Stats* st) {
  const auto opts = lab();
  // One frame a second over one lap: views from everywhere on the eight.
  testkit::PluginHarness h("plugin: sim\npreset: clean\ncolor: false\nfps: 1\ntrajectory: " + trajectory,
                          PluginKind::kSource, opts);
  const auto frames = h.pull();
  ASSERT_GT(frames.size(), 20u);

  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, family);
  td->quad_decimate = 1.0;
  td->quad_sigma = 0.0;
  td->nthreads = 1;
  td->refine_edges = 1;

  for (const Frame& f : frames) {
    ASSERT_EQ(f.image.type(), CV_8UC1);
    ASSERT_TRUE(f.gt_world_from_body.has_value());
    // Ground truth is the camera model's projection of the map through the true pose.
    const Eigen::Isometry3d camera_from_world = (*f.gt_world_from_body * opts.body_from_camera).inverse();
    for (const Detection& gt : f.gt_markers) {
      const auto world = opts.map->find(gt.id)->world_corners();
      for (int j = 0; j < 4; ++j) {
        cv::Point2d px;
        ASSERT_TRUE(opts.camera->project(camera_from_world * world[j], &px));
        EXPECT_LT(std::hypot(px.x - gt.corners[j].x, px.y - gt.corners[j].y), 1e-6);
      }
    }

    image_u8_t im{f.image.cols, f.image.rows, static_cast<int32_t>(f.image.step[0]), f.image.data};
    zarray_t* dets = apriltag_detector_detect(td, &im);
    for (const Detection& gt : f.gt_markers) {
      if (!well_inside(gt, f.image.cols, f.image.rows) || side_px(gt) < 25) continue;
      ++st->expected;
      const apriltag_detection_t* found = nullptr;
      for (int i = 0; i < zarray_size(dets); ++i) {
        apriltag_detection_t* det;
        zarray_get(dets, i, &det);
        if (det->id == gt.id) found = det;
      }
      EXPECT_NE(found, nullptr) << trajectory << " frame " << f.seq << ": marker " << gt.id << " (" << side_px(gt)
                                << " px) not detected";
      if (!found) continue;
      ++st->detected;
      std::array<cv::Point2d, 4> at;
      for (int j = 0; j < 4; ++j) at[j] = cv::Point2d(found->p[3 - j][0] - 0.5, found->p[3 - j][1] - 0.5);
      for (int j = 0; j < 4; ++j) {
        const cv::Point2d e = at[j] - gt.corners[j];
        st->apriltag_err.push_back(std::hypot(e.x, e.y));
        st->bias += e;
        EXPECT_LT(std::hypot(e.x, e.y), 0.75) << trajectory << " frame " << f.seq << " marker " << gt.id << " corner " << j;
      }
      if (side_px(gt) < 40) continue;  // the edge windows need cells >= 5 px
      std::array<cv::Point2d, 4> fine;
      if (!refine_corners(f.image, at, &fine)) continue;
      ++st->refined;
      for (int j = 0; j < 4; ++j) {
        const double err = std::hypot(fine[j].x - gt.corners[j].x, fine[j].y - gt.corners[j].y);
        st->refined_err.push_back(err);
        EXPECT_LE(err, 0.1) << trajectory << " frame " << f.seq << " marker " << gt.id << " corner " << j;
      }
    }
    // No markers that are not there.
    for (int i = 0; i < zarray_size(dets); ++i) {
      apriltag_detection_t* det;
      zarray_get(dets, i, &det);
      EXPECT_TRUE(std::any_of(f.gt_markers.begin(), f.gt_markers.end(), [&](const Detection& g) { return g.id == det->id; }))
          << "libapriltag found id " << det->id << " that the frame does not show";
    }
    apriltag_detections_destroy(dets);
  }
  apriltag_detector_destroy(td);
  tag36h11_destroy(family);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

TEST(RenderAccuracy, CornersMatchTheCameraModelOnBothEights) {
  Stats st;
  check_flight("spiral_eight", &st);
  check_flight("rect_eight", &st);
  ASSERT_GT(st.expected, 150);
  EXPECT_EQ(st.detected, st.expected);
  ASSERT_GT(st.refined, 60);
  const cv::Point2d bias = st.bias / static_cast<double>(st.apriltag_err.size());
  const double max_refined = *std::max_element(st.refined_err.begin(), st.refined_err.end());
  std::cout << "libapriltag: " << st.detected << "/" << st.expected << " markers, corner error median "
            << median(st.apriltag_err) << " px, bias (" << bias.x << ", " << bias.y << ") px\n"
            << "edge-refined: " << st.refined << " markers, corner error median " << median(st.refined_err)
            << " px, max " << max_refined << " px\n";
  EXPECT_LT(std::hypot(bias.x, bias.y), 0.1) << "libapriltag sees the corners shifted on average";
  EXPECT_LT(median(st.apriltag_err), 0.3);
  EXPECT_LE(max_refined, 0.1);
}

TEST(RenderAccuracy, UndistortionInvertsTheCameraModel) {
  const auto camera = CameraModel::load_yaml(std::string(kDir) + "bebop2_camera.yaml");
  for (const double scale : {1.0, 5.0}) {
    const CameraModel lens = sim::rendering_lens(camera, scale);
    double worst = 0;
    for (int y = 0; y < lens.height(); y += 17)
      for (int x = 0; x < lens.width(); x += 13) {
        const Eigen::Vector2d n = sim::undistort_pixel(lens, Eigen::Vector2d(x, y));
        cv::Point2d px;
        ASSERT_TRUE(lens.project(Eigen::Vector3d(n.x(), n.y(), 1.0), &px));
        worst = std::max(worst, std::hypot(px.x - x, px.y - y));
      }
    EXPECT_LT(worst, 1e-7) << "distortion scale " << scale;
  }
}

TEST(RenderAccuracy, MarkerBoxMeanIsTheExactAreaAverage) {
  const sim::TagPattern p = sim::make_tag_pattern("tag36h11", 5);
  const sim::MarkerTexture tex(p, 0.2, 0.05, 0.1f, 0.9f);
  // Brute force: average of a fine grid of point samples over the box.
  auto brute = [&](double x0, double x1, double y0, double y1) {
    double sum = 0;
    int n = 0;
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j < 200; ++j) {
        const double x = x0 + (x1 - x0) * (i + 0.5) / 200, y = y0 + (y1 - y0) * (j + 0.5) / 200;
        if (x < tex.sheet_lo() || x >= tex.sheet_hi() || y < tex.sheet_lo() || y >= tex.sheet_hi()) continue;
        sum += tex.cell_albedo(static_cast<int>(x), static_cast<int>(y));
        ++n;
      }
    return n ? sum / n : 0.0;
  };
  const double boxes[][4] = {{3.2, 3.9, 4.1, 4.3}, {2.5, 7.5, 1.0, 9.0}, {0.2, 2.4, 0.1, 1.9}, {5.05, 5.95, 5.05, 5.95}};
  for (const auto& b : boxes) {
    float coverage;
    const float mean = tex.box_mean(b[0], b[1], b[2], b[3], &coverage);
    EXPECT_NEAR(mean, brute(b[0], b[1], b[2], b[3]), 2e-3) << b[0] << " " << b[2];
  }
  // The black square's top-left corner is at the marker's (-s/2, +s/2).
  EXPECT_NEAR(tex.to_cell_x(-0.1f), p.border_start() + (tex.grid_cells() - p.total_width) / 2, 1e-5);
  EXPECT_NEAR(tex.to_cell_y(0.1f), p.border_start() + (tex.grid_cells() - p.total_width) / 2, 1e-5);
  float coverage;
  tex.box_mean(tex.sheet_hi() - 0.5, tex.sheet_hi() + 0.5, 5, 6, &coverage);
  EXPECT_NEAR(coverage, 0.5, 1e-6);
}
