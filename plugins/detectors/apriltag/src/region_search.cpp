#include "region_search.hpp"

#include <algorithm>
#include <cmath>

#include "yolotag/common/box.hpp"

namespace yolotag::apriltag {

std::vector<cv::Rect> search_regions(const MarkerPrediction& prediction, double reach, cv::Size image) {
  std::vector<cv::Rect> regions;
  for (const auto& m : prediction.markers) {
    if (m.region.area() <= 0) continue;
    cv::Rect r = m.region;
    if (reach > 0) {
      const cv::Rect2d square = common::box_of(m.corners);
      const int grow = static_cast<int>(std::ceil(reach * std::max(square.width, square.height)));
      r = cv::Rect(r.x - grow, r.y - grow, r.width + 2 * grow, r.height + 2 * grow) & cv::Rect(cv::Point(0, 0), image);
    }
    if (r.area() > 0) regions.push_back(r);
  }
  // Merge until no two overlap (a merged box may reach a third one).
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < regions.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < regions.size(); ++j) {
        if ((regions[i] & regions[j]).area() > 0) {
          regions[i] |= regions[j];
          regions.erase(regions.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
  return regions;
}

}  // namespace yolotag::apriltag
