#pragma once
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "yolotag/pose_estimate.hpp"
#include "yolotag/stage.hpp"
#include "yolotag/telemetry.hpp"

namespace yolotag {

// What the runtime knows about the frame whose pose is filtered, for filters that use more
// than the pose (the frame's index to look up feedback such as a controller's commanded
// acceleration, the vehicle's telemetry).
struct FilterInput {
  const PoseEstimate& raw;
  std::uint64_t index = 0;                      // FrameResult::index: 0-based run index
  const VehicleTelemetry* telemetry = nullptr;  // Frame::telemetry, null when the frame has none
  bool live = false;                            // the source is live (Source::is_live())
  // Frame::received: when a live source got the frame (ages the telemetry against the image).
  std::optional<std::chrono::steady_clock::time_point> received;
};

// Smooths the pose sequence. Contract: every estimate pushed comes out exactly once, in order.
// A causal filter returns one estimate per push; a non-causal one (zero-phase) may hold
// estimates and return them later, at the latest from flush().
class Filter : public Stage {
 public:
  ~Filter() override;  // out of line: one type_info for every library
  virtual std::vector<PoseEstimate> push(const PoseEstimate& raw) = 0;
  // The runtime calls this one; a filter that needs only the pose keeps the default.
  virtual std::vector<PoseEstimate> push_input(const FilterInput& input) { return push(input.raw); }
  virtual std::vector<PoseEstimate> flush() { return {}; }
};

}  // namespace yolotag
