#pragma once
// The rendering lens: the pipeline's CameraModel, optionally with its distortion scaled (a
// lens that differs from its calibration), and the per-pixel rays it sees, undistorted once.

#include <vector>

#include <Eigen/Core>

#include "yolotag/camera_model.hpp"

namespace yolotag::sim {

// The camera model the images are rendered with: `calibrated` with every distortion
// coefficient multiplied by `distortion_scale` (1 = the calibration is exact).
CameraModel rendering_lens(const CameraModel& calibrated, double distortion_scale);

// Unit ray directions in the optical frame through every pixel centre (OpenCV convention:
// pixel (i, j) has its centre at (i, j)), structure-of-arrays for the render loops.
class RayTable {
 public:
  explicit RayTable(const CameraModel& lens);
  int width() const { return width_; }
  int height() const { return height_; }
  const float* x() const { return x_.data(); }
  const float* y() const { return y_.data(); }
  const float* z() const { return z_.data(); }
  Eigen::Vector3d ray(int col, int row) const {
    const std::size_t i = static_cast<std::size_t>(row) * width_ + col;
    return Eigen::Vector3d(x_[i], y_[i], z_[i]);
  }

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> x_, y_, z_;
};

// Distorted pixel -> normalised undistorted coordinates, by Newton iterations on the
// plumb_bob model to 1e-12 (tighter than OpenCV's fixed-point undistortPoints).
Eigen::Vector2d undistort_pixel(const CameraModel& lens, const Eigen::Vector2d& pixel);

}  // namespace yolotag::sim
