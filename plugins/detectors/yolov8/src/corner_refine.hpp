#pragma once
// Sub-pixel refinement of a marker's four corners at full resolution: each edge of the
// approximate quad is re-found as the strongest intensity step along its normal (sub-pixel by
// a parabola through the gradient peak), a line is fitted to each edge's points, and the
// corners become the intersections of adjacent lines. A marker's black square on its white
// margin gives four straight, high-contrast edges, which this uses; a corner detector on the
// corners alone would not (they are L-shaped, not saddles). Because the corners come from
// lines, a corner outside the image can be placed from the visible parts of its two edges.

#include <array>

#include <opencv2/core.hpp>

namespace yolotag::yolov8 {

struct RefineOptions {
  double search_fraction = 0.15;  // search +- this fraction of the edge length along the normal
  double min_search_px = 2.0;
  double max_search_px = 12.0;
  int samples_per_edge = 16;
  // Which step is the square's edge, going inward: +1 light to dark (a black square on its
  // white margin), -1 dark to light (a reversed-border family, tagStandard41h12), 0 either.
  // A wide search needs it: within a fifth of the side lie the margin's outer edge (the other
  // way round) and, inside, the code's cells (both ways, at least two cells in).
  int inside_darker = 0;
  // An edge that runs out of the image is fitted from its visible part when the points found
  // there span at least min_visible_span of the edge's length; a corner outside the image then
  // comes from its two lines. Off: every edge must lie wholly inside (half its samples found).
  bool allow_cut = false;
  double min_visible_span = 0.3;
};

// `grey` CV_8UC1. Corners in the framework's order (TL, TR, BR, BL) and pixel convention.
// Returns false (and leaves `corners` alone) when an edge is not found or the result moved a
// corner further than the search distance (twice that for a corner outside the image).
bool refine_corners(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& options = {});

// For corners off by up to `coarse_fraction` of the side (a network's keypoints on a large or
// steeply tilted marker are off by 5-20 % of its side, beyond the fine search): a first pass
// searching that far with options.inside_darker as given (it should not be 0), then
// refine_corners with `options` from its result. False (corners untouched) when either fails.
bool refine_corners_wide(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& options,
                         double coarse_fraction = 0.2);

}  // namespace yolotag::yolov8
