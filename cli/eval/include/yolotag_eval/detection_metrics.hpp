#pragma once
// Scoring a detector against ground-truth marker corners.
//
// Files (CSV with a header; extra columns are ignored):
//   detections     frame,t,id,confidence,x0,y0,x1,y1,x2,y2,x3,y3   (the csv sink's detections_path)
//   ground truth   frame,t,id,x0,y0,x1,y1,x2,y2,x3,y3              (confidence optional)
// Corners in the framework's order TL, TR, BR, BL, pixels, OpenCV convention.
//
// Matching, per frame: a detection and a ground-truth marker match when their ids agree and
// the axis-aligned boxes around their corners overlap with IoU >= min_iou. Detections are
// taken by decreasing confidence; each ground-truth marker matches at most once.
//   recall    = matched / ground-truth markers
//   precision = matched / detections
//   corner error of a match = |c_k - g_k| for each corner k (same corner order)
//   wrong_id  = unmatched detections that overlap (IoU >= min_iou) a ground-truth marker
//               of another id in the same frame

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval {

struct MarkerObservation {
  std::int64_t frame = 0;
  double t = kNaN;
  int id = -1;
  double confidence = 1.0;
  std::array<Eigen::Vector2d, 4> corners{};
  std::size_t line = 0;
};

// Throws InputError naming file:line on missing columns, bad numbers, wrong field counts.
// A file with a header and no rows is valid (no markers at all).
std::vector<MarkerObservation> read_marker_file(const std::filesystem::path& path);
std::vector<MarkerObservation> parse_marker_csv(const std::string& text, const std::string& name);

struct DetectionScore {
  double min_iou = 0.5;
  std::size_t n_gt = 0, n_detections = 0, matched = 0, wrong_id = 0;
  double recall = kNaN, precision = kNaN;
  double corner_mean_px = kNaN, corner_rmse_px = kNaN, corner_max_px = kNaN;  // over matched corners
};

DetectionScore score_detections(const std::vector<MarkerObservation>& detections,
                                const std::vector<MarkerObservation>& ground_truth,
                                double min_iou = 0.5);

}  // namespace yolotag::eval
