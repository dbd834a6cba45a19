#pragma once
// Sub-pixel refinement of a marker's four corners at full resolution: each edge of the
// approximate quad is re-found as the strongest intensity step along its normal (sub-pixel by
// a parabola through the gradient peak), a line is fitted to each edge's points, and the
// corners become the intersections of adjacent lines. A marker's black square on its white
// margin gives four straight, high-contrast edges, which this uses; a corner detector on the
// corners alone would not (they are L-shaped, not saddles).

#include <array>

#include <opencv2/core.hpp>

namespace yolotag::yolov8 {

struct RefineOptions {
  double search_fraction = 0.15;  // search +- this fraction of the edge length along the normal
  double min_search_px = 2.0;
  double max_search_px = 12.0;
  int samples_per_edge = 16;
};

// `grey` CV_8UC1. Corners in the framework's order (TL, TR, BR, BL) and pixel convention.
// Returns false (and leaves `corners` alone) when an edge is not found or the result moved a
// corner further than the search distance.
bool refine_corners(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& options = {});

}  // namespace yolotag::yolov8
