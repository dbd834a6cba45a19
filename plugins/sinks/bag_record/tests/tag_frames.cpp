#include "tag_frames.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/tag_image.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"

namespace yolotag::bag::testing {

namespace {

// The tag's image with its white border, scaled by `s` with hard pixel edges; `*lo`, `*hi`:
// the black square's outer edges in cells.
cv::Mat tag_image(int id, int s, int* lo, int* hi) {
  const apriltag::TagImage tag = apriltag::family_tag_image("tag36h11", id);
  *lo = tag.border_start;
  *hi = *lo + tag.width_at_border;
  cv::Mat big;
  cv::resize(tag.cells, big, cv::Size(), s, s, cv::INTER_NEAREST);
  return big;
}

}  // namespace

cv::Mat render_tags(const CameraModel& camera, const LandmarkMap& map,
                    const Eigen::Isometry3d& world_from_camera) {
  cv::Mat gray(camera.height(), camera.width(), CV_8UC1, cv::Scalar(180));
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  constexpr int s = 16;
  for (const Landmark& m : map.landmarks()) {
    const auto corners = m.world_corners();
    std::vector<cv::Point2f> dst;
    for (const auto& w : corners) {
      const Eigen::Vector3d p = camera_from_world * w;
      if (p.z() <= 0.1) break;
      dst.emplace_back(static_cast<float>(camera.fx() * p.x() / p.z() + camera.cx()),
                       static_cast<float>(camera.fy() * p.y() / p.z() + camera.cy()));
    }
    if (dst.size() != 4) continue;
    int lo_cell = 0, hi_cell = 0;
    const cv::Mat tag = tag_image(m.id, s, &lo_cell, &hi_cell);
    // The black square's outer edges are the marker's corners; pixel centres at integers.
    const float lo = static_cast<float>(s * lo_cell) - 0.5f, hi = static_cast<float>(s * hi_cell) - 0.5f;
    const std::vector<cv::Point2f> src{{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
    const cv::Mat H = cv::getPerspectiveTransform(src, dst);
    cv::Mat warped, mask;
    cv::warpPerspective(tag, warped, H, gray.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    cv::warpPerspective(cv::Mat(tag.size(), CV_8UC1, cv::Scalar(255)), mask, H, gray.size(),
                        cv::INTER_NEAREST, cv::BORDER_CONSTANT, 0);
    warped.copyTo(gray, mask);
  }
  cv::Mat bgr;
  cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunStats run_pipeline_yaml(const std::string& yaml, const std::string& name, const std::filesystem::path& dir) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  const PipelineConfig config = load_pipeline_text(yaml, name, dir, {}, registry);
  return run_pipeline(config, RunOptions{});
}

}  // namespace yolotag::bag::testing
