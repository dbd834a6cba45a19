#pragma once
// The apriltag detector's tracking mode (track: true): which crops of the frame it searches for
// a prediction. The prediction itself (where markers must appear) and the rule which decodes
// count are the SDK's (yolotag/marker_prediction.hpp).

#include <array>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

#include "yolotag/marker_prediction.hpp"

namespace yolotag::apriltag {

// The crops to search: the predicted markers' regions, each grown by `reach` of its predicted
// square's size on every side and clipped to `image`, overlapping ones merged into their
// bounding box (a tag is never split between two crops, and no pixel is searched twice).
std::vector<cv::Rect> search_regions(const MarkerPrediction& prediction, double reach, cv::Size image);

// Which decodes in them it accepts: the SDK's rule (every tracking detector's).
using yolotag::agrees_with_prediction;

}  // namespace yolotag::apriltag
