#pragma once
// Truncated bags. A bag's index sits at its end, so a recording that was killed (a `.active`
// file) or a copy cut short cannot be opened at all by rosbag, although every chunk before
// the cut is intact. ROS's own tool for this is `rosbag reindex`; we run it on a copy in a
// temp folder (the user's file is never written) and read what it recovered.

#include <filesystem>
#include <string>

namespace yolotag::bag {

class RecoveredBag {
 public:
  // Runs `rosbag reindex --output-dir TMP bag`. Throws std::runtime_error with the tool's
  // output when it is missing or fails.
  explicit RecoveredBag(const std::filesystem::path& bag);
  ~RecoveredBag();  // removes the temp folder
  RecoveredBag(const RecoveredBag&) = delete;
  RecoveredBag& operator=(const RecoveredBag&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path dir_, path_;
};

}  // namespace yolotag::bag
