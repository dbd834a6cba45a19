#pragma once
// Axis-aligned boxes and their overlap: the one IoU of the tree (NMS in the yolov8 decoder,
// the region decoder's choice of tag, the scoring of detections).

#include <algorithm>
#include <array>

#include <opencv2/core/types.hpp>

namespace yolotag::common {

// Intersection over union of two boxes; 0 when both are empty. Templated so the yolov8
// decoder's NMS keeps its float arithmetic and everything else uses double.
template <class T>
T iou(const cv::Rect_<T>& a, const cv::Rect_<T>& b) {
  const T inter = (a & b).area();
  const T uni = a.area() + b.area() - inter;
  return uni > T(0) ? inter / uni : T(0);
}

// The smallest axis-aligned box around the four corners of a marker.
inline cv::Rect2d box_of(const std::array<cv::Point2d, 4>& c) {
  double x0 = c[0].x, y0 = c[0].y, x1 = x0, y1 = y0;
  for (const auto& p : c) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

}  // namespace yolotag::common
