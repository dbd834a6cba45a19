#include "yolotag/stage_context.hpp"

#include <iostream>
#include <mutex>

namespace yolotag {

void StageContext::warn(const std::string& message) const {
  static std::mutex mutex;  // stages warn from their own threads
  std::lock_guard<std::mutex> lock(mutex);
  std::cerr << "warning: " << (stage.empty() ? "" : stage + ": ") << message << '\n';
}

}  // namespace yolotag
