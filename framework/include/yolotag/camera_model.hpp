#pragma once
// A pinhole camera with plumb_bob (Brown-Conrady k1 k2 p1 p2 k3) distortion, as ROS
// camera_info describes it. Pixel convention: OpenCV's (pixel centres at integers).

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace yolotag {

class CameraModel {
 public:
  CameraModel() = default;
  CameraModel(int width, int height, const cv::Matx33d& K, const std::array<double, 5>& dist,
              std::string name = "camera");

  // Reads a ROS camera_info YAML (camera_calibration's format: image_width, image_height,
  // camera_matrix, distortion_model plumb_bob, distortion_coefficients). Throws ConfigError
  // naming the file, line and key on any problem.
  static CameraModel load_yaml(const std::filesystem::path& path);

  int width() const { return width_; }
  int height() const { return height_; }
  const cv::Matx33d& K() const { return K_; }
  double fx() const { return K_(0, 0); }
  double fy() const { return K_(1, 1); }
  double cx() const { return K_(0, 2); }
  double cy() const { return K_(1, 2); }
  // k1, k2, p1, p2, k3 (OpenCV order).
  const std::array<double, 5>& distortion() const { return dist_; }
  cv::Mat distortion_mat() const;  // 1x5 CV_64F, for OpenCV calls
  const std::string& name() const { return name_; }
  bool has_distortion() const;

  // Projects a point in the optical frame (z forward) to distorted pixel coordinates.
  // Returns false for points at or behind the camera.
  bool project(const Eigen::Vector3d& p_camera, cv::Point2d* pixel) const;
  // Distorted pixel -> normalised undistorted image coordinates (x/z, y/z).
  cv::Point2d undistort_normalised(const cv::Point2d& pixel) const;

 private:
  int width_ = 0, height_ = 0;
  cv::Matx33d K_ = cv::Matx33d::eye();
  std::array<double, 5> dist_{};
  std::string name_;
};

}  // namespace yolotag
