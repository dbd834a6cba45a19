#include "yolotag/apriltag/corner_convention.hpp"

namespace yolotag::apriltag {

std::array<cv::Point2d, 4> framework_corners(const apriltag_detection_t& det, double scale, cv::Point2d origin) {
  std::array<cv::Point2d, 4> out;
  for (int i = 0; i < 4; ++i) {
    const int k = kLibCornerOfFrameworkCorner[static_cast<std::size_t>(i)];
    // Evaluated as origin + p / scale, then the offset: the order the region decoder always
    // used, so its corners stay bit-identical.
    out[static_cast<std::size_t>(i)] =
        cv::Point2d(origin.x + det.p[k][0] / scale + kPixelOffset, origin.y + det.p[k][1] / scale + kPixelOffset);
  }
  return out;
}

}  // namespace yolotag::apriltag
