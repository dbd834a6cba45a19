#pragma once
// libapriltag's corners -> the framework's: the one place that knows the conversion. libapriltag 3.3 reports p[0..3] at the tag
// coordinates (-1, 1), (1, 1), (1, -1), (-1, -1) of its homography, whose y axis points down
// the family's image: bottom-left, bottom-right, top-right, top-left of the tag seen upright
// (counter-clockwise on screen). Its pixel coordinates put pixel centres at +0.5 (the top-left
// pixel spans [0, 1]); the framework's (OpenCV's) put them at integers. The rendered-marker
// test checks both facts against a tag drawn at a known pose.

#include <array>

#include <opencv2/core/types.hpp>

extern "C" {
#include <apriltag/apriltag.h>
}

namespace yolotag::apriltag {

// Index into apriltag_detection_t::p of each framework corner (TL, TR, BR, BL).
constexpr std::array<int, 4> kLibCornerOfFrameworkCorner = {3, 2, 1, 0};
// Added to libapriltag's coordinates to get OpenCV's.
constexpr double kPixelOffset = -0.5;

// The detection's corners in the framework's order and pixel convention. For a detection in
// an image that is a crop of the frame scaled by `scale` (crop pixel = scale * frame pixel
// from the crop's top-left `origin`), pass both to get frame coordinates.
std::array<cv::Point2d, 4> framework_corners(const apriltag_detection_t& det, double scale = 1.0,
                                             cv::Point2d origin = {0.0, 0.0});

}  // namespace yolotag::apriltag
