#pragma once
// One marker found in one image.

#include <array>
#include <string>

#include <opencv2/core/types.hpp>

namespace yolotag {

// Corner order, fixed for every detector: top-left, top-right, bottom-right, bottom-left of
// the marker seen upright, as its tag family renders it (for AprilTag: as the family's
// image of the tag). Pixel convention: OpenCV's, pixel centres at integer coordinates, so
// the centre of the top-left pixel is (0, 0).
enum CornerIndex { kTopLeft = 0, kTopRight = 1, kBottomRight = 2, kBottomLeft = 3 };

struct Detection {
  int id = -1;                             // marker id within the family
  double confidence = 0.0;                 // detector-specific, in [0, 1]
  std::array<cv::Point2d, 4> corners{};    // see CornerIndex
  cv::Rect2d box;                          // axis-aligned box around the marker, pixels
  std::string detector;                    // plugin that produced it ("apriltag", "yolov8", ...)
};

}  // namespace yolotag
