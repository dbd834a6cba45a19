#pragma once
// Everything the pipeline produced for one frame: what sinks receive.

#include <cstdint>
#include <optional>
#include <vector>

#include "yolotag/detection.hpp"
#include "yolotag/frame.hpp"
#include "yolotag/pose_estimate.hpp"

namespace yolotag {

struct FrameResult {
  std::uint64_t index = 0;             // 0-based position of the frame in this run
  Frame frame;                          // image may be empty for frames a non-causal filter held
  std::vector<Detection> detections;    // empty without a detector
  std::optional<PoseEstimate> raw_pose; // solver output; empty without a solver
  std::optional<PoseEstimate> pose;     // after the filter (== raw_pose without one)
};

}  // namespace yolotag
