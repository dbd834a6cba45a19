#pragma once
#include <vector>

#include "yolotag/pose_estimate.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

// Smooths the pose sequence. Contract: every estimate pushed comes out exactly once, in order.
// A causal filter returns one estimate per push; a non-causal one (zero-phase) may hold
// estimates and return them later, at the latest from flush().
class Filter : public Stage {
 public:
  ~Filter() override;  // out of line: one type_info for every library
  virtual std::vector<PoseEstimate> push(const PoseEstimate& raw) = 0;
  virtual std::vector<PoseEstimate> flush() { return {}; }
};

}  // namespace yolotag
