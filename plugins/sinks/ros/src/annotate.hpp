#pragma once
// The image with the detections drawn on it, for the ros sink's optional image topic
// (rqt_image_view, RViz): each marker's outline, its top-left corner and its id.

#include <vector>

#include <opencv2/core/mat.hpp>

#include "yolotag/detection.hpp"
#include "yolotag/pose_estimate.hpp"

namespace yolotag::ros1 {

// A BGR copy of `image` (gray is expanded) with `detections` and, when valid, the pose's
// x, y, z, yaw written in the corner.
cv::Mat annotate(const cv::Mat& image, const std::vector<Detection>& detections,
                 const PoseEstimate* pose);

}  // namespace yolotag::ros1
