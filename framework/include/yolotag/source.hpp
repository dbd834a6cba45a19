#pragma once
#include <memory>
#include <optional>

#include "yolotag/camera_model.hpp"
#include "yolotag/frame.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

class Source : public Stage {
 public:
  ~Source() override;  // out of line: one type_info for every library
  // The next frame, or nullopt at the end of input. Throw StageError for broken input: the
  // runtime keeps everything produced before it.
  virtual std::optional<Frame> next() = 0;
  // Live sources (cameras, drones) run at their own pace: the runtime keeps only the newest
  // frame when downstream is busy and counts the drops. Offline sources are lossless.
  virtual bool is_live() const { return false; }
  // Total frames when known in advance (progress and ETA); nullopt otherwise.
  virtual std::optional<std::size_t> frame_count() const { return std::nullopt; }
  // A calibration the input itself carries (a bag's camera_info), known after configure().
  // When set, it replaces the pipeline's `camera:` model for every stage after the source.
  virtual std::shared_ptr<const CameraModel> camera_model() const { return nullptr; }
  // Called from another thread when the run is asked to stop (Ctrl-C): a source blocked in
  // next() waiting for a live frame should return nullopt soon after. Must be thread-safe.
  virtual void interrupt() {}
};

}  // namespace yolotag
