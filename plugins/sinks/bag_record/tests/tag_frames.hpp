#pragma once
// Frames of the lab wall for the record/replay test: libapriltag's own tag images warped by
// the exact homography of each marker for a camera pose. Not a simulator (no blur, noise or
// lighting; the sim source is that): only real enough for the apriltag detector and a PnP
// solver to produce poses, whose identity across record and replay is what is tested.

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <filesystem>
#include <string>

#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/run_stats.hpp"

namespace yolotag::bag::testing {

// A BGR image of the wall (tag36h11 markers of `map`) seen from `world_from_camera` (optical
// frame), ignoring distortion.
cv::Mat render_tags(const CameraModel& camera, const LandmarkMap& map,
                    const Eigen::Isometry3d& world_from_camera);

// The whole file as text ("" when it cannot be read).
std::string slurp(const std::filesystem::path& file);

// Runs a pipeline given as YAML text (relative paths against `dir`) with the plugins the
// runtime finds, as yolotag-run would.
RunStats run_pipeline_yaml(const std::string& yaml, const std::string& name, const std::filesystem::path& dir);

}  // namespace yolotag::bag::testing
