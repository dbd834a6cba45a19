#include "corner_convention.hpp"

namespace yolotag::apriltag {

std::array<cv::Point2d, 4> framework_corners(const apriltag_detection_t& det) {
  std::array<cv::Point2d, 4> out;
  for (int i = 0; i < 4; ++i) {
    const int k = kLibCornerOfFrameworkCorner[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = cv::Point2d(det.p[k][0] + kPixelOffset, det.p[k][1] + kPixelOffset);
  }
  return out;
}

}  // namespace yolotag::apriltag
