#pragma once
// A marker blurred across its cells, read and measured together: its code by likelihood through
// the corners a caller has (apriltag::BlurredCodeReader::guess: one blur), its corners fitted to the image of
// that code (fit_tag_template), and the code read again, with the limits and guards, through the
// fitted corners. Corners a few pixels off (a network's on a blurred marker) cost the read its
// likelihood ratio; once fitted to the nearest code's image they are the marker's (the fit is
// ruled by the border and the cells the nearest code shares with the true one), and the second
// read decides.

#include <array>
#include <optional>

#include <opencv2/core.hpp>

#include "yolotag/apriltag/blurred_code_reader.hpp"

namespace yolotag::yolov8 {

struct BlurredMarker {
  int id = -1;
  std::array<cv::Point2d, 4> corners{};  // tag order (TL, TR, BR, BL), fitted
  apriltag::BlurredReading reading;      // the second read's
  double sigma_cells = 0.0;              // the fitted blur's larger sigma, in cells
};

// A first read explaining less than this of the pixels' variance is no marker worth a fit.
constexpr double kBlurredFirstMinExplained = 0.3;

// The chain without the acceptance: the first guess, the fit, and the second read's nearest code
// and statistics through the fitted corners (`corners` of the result: those fitted, in the first
// guess's order). nullopt when the first read explains too little or the fit fails. For the
// calibration of the limits (calibrate-blurred-read), which must see what the detector reads.
struct BlurredFit {
  apriltag::BlurredReading reading;
  std::array<cv::Point2d, 4> corners{};
  double sigma_cells = 0.0;
};
std::optional<BlurredFit> fit_blurred_marker(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                             const apriltag::BlurredCodeReader& reader);

// `corners` as CodeReader::read takes them. nullopt when the first read explains too little, the
// fit fails, or the second read is refused (limits, then the rival families' check).
std::optional<BlurredMarker> read_blurred_marker(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                                 const apriltag::BlurredCodeReader& reader,
                                                 const apriltag::BlurredLimits& limits);

}  // namespace yolotag::yolov8
