#include "region_search.hpp"

namespace yolotag::apriltag {

std::vector<cv::Rect> search_regions(const MarkerPrediction& prediction) {
  std::vector<cv::Rect> regions;
  for (const auto& m : prediction.markers)
    if (m.region.area() > 0) regions.push_back(m.region);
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
