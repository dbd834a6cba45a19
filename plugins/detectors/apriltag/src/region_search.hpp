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

// How much further than the prediction's region a family's code reaches, as a fraction of the
// marker's square: the region's quiet zone (PredictionOptions::quiet_zone) is sized for tag36h11,
// whose code reaches 1/8 past its square; tagStandard41h12's reaches 2/5 (its outer data ring),
// so its regions grow by the difference, 0.275. 0 for the families that reach no further.
double reach_past_region(const std::string& family);

// The crops to search: the predicted markers' regions, each grown by `reach` of its predicted
// square's size on every side and clipped to `image`, overlapping ones merged into their
// bounding box (a tag is never split between two crops, and no pixel is searched twice).
std::vector<cv::Rect> search_regions(const MarkerPrediction& prediction, double reach, cv::Size image);

// Which decodes in them it accepts: the SDK's rule (every tracking detector's).
using yolotag::agrees_with_prediction;

}  // namespace yolotag::apriltag
