#pragma once
#include <vector>

#include "yolotag/detection.hpp"
#include "yolotag/frame.hpp"
#include "yolotag/pose_estimate.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

class Solver : public Stage {
 public:
  ~Solver() override;  // out of line: one type_info for every library
  // One body pose from all detections of the frame (markers not in the map are ignored), or
  // an invalid estimate with the reason.
  virtual PoseEstimate solve(const Frame& frame, const std::vector<Detection>& detections) = 0;
};

}  // namespace yolotag
