#pragma once
// Motion blur from the camera's actual motion during the exposure.
//
// The sharp image is rendered at the middle of the exposure. Each 16x16 tile takes the world
// point seen at its centre (from the depth buffer), projects it with the camera poses at the
// start and the end of the exposure, and averages the sharp image along that image-space
// segment (bilinear samples at most 1 px apart). Camera rotation, translation and vibration
// all enter through the poses; the scene is static, so depth gives the full image motion.

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "lens.hpp"
#include "renderer.hpp"

namespace yolotag::sim {

struct ExposurePoses {
  Eigen::Isometry3d start, mid, end;  // world_from_camera (optical frame)
};

// Image motion (pixels, end minus start) of the point seen at pixel (col, row) at distance
// `depth` along its ray; zero when either projection fails.
Eigen::Vector2d exposure_motion(const CameraModel& lens, const RayTable& rays, const ExposurePoses& poses, int col,
                                int row, float depth);

// Blurs `sharp` (CV_8UC3) into `out`. Tiles whose motion is under 0.3 px are copied.
// `depth` is the renderer's buffer for `sharp` (rendered at poses.mid).
void apply_motion_blur(const cv::Mat& sharp, const std::vector<float>& depth, const Renderer& renderer,
                       const ExposurePoses& poses, cv::Mat* out);

}  // namespace yolotag::sim
