#pragma once
#include <vector>

#include "yolotag/detection.hpp"
#include "yolotag/frame.hpp"
#include "yolotag/stage.hpp"

namespace yolotag {

class Detector : public Stage {
 public:
  ~Detector() override;  // out of line: one type_info for every library
  // Every marker found in the frame, corners in the framework's order and pixel convention.
  virtual std::vector<Detection> detect(const Frame& frame) = 0;
};

}  // namespace yolotag
