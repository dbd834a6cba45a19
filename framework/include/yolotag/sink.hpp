#pragma once
#include "yolotag/frame_result.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

struct RunStats;

// Receives every frame's result, in frame order. close() must flush: after it returns, every
// row written so far is complete on disk (or on the wire).
class Sink : public Stage {
 public:
  ~Sink() override;  // out of line: one type_info for every library
  virtual void write(const FrameResult& result) = 0;
  // Called once after the last write and before close(), with the run's statistics.
  virtual void on_run_end(const RunStats& /*stats*/) {}
};

}  // namespace yolotag
