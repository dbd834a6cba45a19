#pragma once
// Corners of a blurred marker whose code is known, fitted to its whole image. Under blur wider
// than a cell the step along each edge is no longer the square's edge alone: the cells next to
// it (the white margin outside, the code's cells inside) blur into it and move the strongest
// step (refine_corners) outwards or inwards with the code. Once the code is read, the marker's
// whole appearance is known up to blur and lighting, so the corners can instead be fitted to it:
// the family's image of the tag (every cell, the margin ring included), mapped into the frame
// through the homography of the four corners and blurred by an elliptic Gaussian (defocus and
// motion streaks), against the frame's pixels, with the lighting (offset and gain, each a plane
// across the tag) and the level of what lies beyond the tag image solved in closed form. The blur's covariance is fitted with
// the corners (Gauss-Newton with Levenberg damping, the lighting projected out of each step as
// in variable projection): the corners' derivatives by differences with the lighting held, the
// blur's in closed form (the heat equation: half the blurred template's second derivatives).

#include <array>

#include <opencv2/core.hpp>

#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::yolov8 {

struct TemplateFitOptions {
  int max_iterations = 25;
  double initial_sigma_px = 1.5;
  // A result is refused when a corner moved further than this fraction of the marker's side,
  // the blur's larger sigma exceeds max_sigma_px, or the fit explains too little of the pixels'
  // variance (min_explained: 1 - residual variance / pixel variance over the fitted region).
  double max_move_fraction = 0.15;
  double max_sigma_px = 12.0;
  double min_explained = 0.6;
  // Pixels whose place on the tag lies within this many cells of the tag image's outer edge
  // are not fitted: beyond it lies whatever the marker was stuck on.
  double edge_cells = 0.5;
};

struct TemplateFit {
  bool ok = false;
  std::array<cv::Point2d, 4> corners{};  // tag order (TL, TR, BR, BL), OpenCV pixels
  double sigma_px = 0.0;                 // the fitted blur: its larger sigma
  double sigma_minor_px = 0.0;           // and its smaller
  double sigma_cells = 0.0;              // the larger sigma in the marker's cells
  double explained = 0.0;                // 1 - residual / pixel variance
  int iterations = 0;
};

// `grey` CV_8UC1; `corners` in the tag's order (as CodeReader::tag_corners gives them), the
// outer corners of the square of tag.width_at_border cells. Returns ok = false, corners as given,
// when the region leaves the image or the fit is refused (options above).
TemplateFit fit_tag_template(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                             const yolotag::apriltag::TagImage& tag, const TemplateFitOptions& options = {});

}  // namespace yolotag::yolov8
