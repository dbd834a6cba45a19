#pragma once
// Motion blur from the camera's actual motion during the exposure.
//
// The sharp image is rendered at the middle of the exposure. Each 16x16 tile takes the world
// point seen at its centre (from the depth buffer), projects it with the camera poses at the
// start and the end of the exposure, and averages the sharp image along that image-space
// segment (bilinear samples at most 1 px apart). Camera rotation, translation and vibration
// all enter through the poses; the scene is static, so depth gives the full image motion.
// The motion is found once per frame (MotionField) and applied to every image plane, the
// half-resolution chroma planes with half the motion.

#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "lens.hpp"
#include "planar_image.hpp"
#include "renderer.hpp"

namespace yolotag::sim {

struct ExposurePoses {
  Eigen::Isometry3d start, mid, end;  // world_from_camera (optical frame)
};

// Image motion (pixels, end minus start) of the point seen at pixel (col, row) at distance
// `depth` along its ray; zero when either projection fails.
Eigen::Vector2d exposure_motion(const CameraModel& lens, const RayTable& rays, const ExposurePoses& poses, int col,
                                int row, float depth);

// One motion vector (full-resolution pixels, end minus start) per kTile x kTile tile.
struct MotionField {
  static constexpr int kTile = 16;
  int cols = 0, rows = 0;
  std::vector<Eigen::Vector2f> motion;  // row-major, cols x rows
  const Eigen::Vector2f& at(int tile_col, int tile_row) const {
    return motion[static_cast<std::size_t>(tile_row) * cols + tile_col];
  }
};

// `depth` is the renderer's buffer for the frame rendered at poses.mid.
MotionField exposure_motion_field(const Renderer& renderer, const std::vector<float>& depth,
                                  const ExposurePoses& poses);

// Blurs one plane (CV_8UC1, else std::invalid_argument) whose samples are `subsampling`
// full-resolution pixels apart (1: the image size; 2: 4:2:0 chroma) into `out`. Tiles moving
// under 0.3 px are copied; motions over 76 samples (longer than exposure_motion_field gives)
// are shortened to 76.
void blur_plane(const cv::Mat& sharp, const MotionField& field, int subsampling, cv::Mat* out);

// Every plane of `image`, in place.
void apply_motion_blur(const MotionField& field, PlanarImage* image);

}  // namespace yolotag::sim
