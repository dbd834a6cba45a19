#pragma once
// One image from a source, with what the source knows about it.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "yolotag/detection.hpp"

namespace yolotag {

struct Frame {
  std::uint64_t seq = 0;   // the source's own sequence number (may skip when frames drop)
  double t = 0.0;          // timestamp, seconds, source clock
  cv::Mat image;           // CV_8UC3 BGR or CV_8UC1 gray

  // Ground truth, where the source knows it (sim, bags with motion capture).
  std::optional<Eigen::Isometry3d> gt_world_from_body;
  // Ground-truth marker corners in this image (sim): lets evaluation score detectors.
  std::vector<Detection> gt_markers;
};

}  // namespace yolotag
