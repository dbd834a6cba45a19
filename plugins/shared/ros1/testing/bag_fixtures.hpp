#pragma once
// Writes small bags with rosbag's own writer for the bag source's tests: images with a
// deterministic pattern per frame, ground truth on an analytic trajectory, camera_info.

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

namespace yolotag::bag::testing {

struct SyntheticBag {
  std::string path;
  int frames = 10;
  double fps = 30.0;
  double t0 = 100.0;                     // stamp of the first frame (header and bag time)
  std::string encoding = "bgr8";         // mono8, bgr8, rgb8, png, jpeg, or anything (raw)
  std::string image_topic = "/cam/image_raw";
  std::string gt_type;                   // "", "pose", "transform", "odom"
  std::string gt_topic = "/vicon/drone";
  double gt_rate = 100.0;
  double gt_start = 99.0, gt_end = 101.0;  // ground truth covers [gt_start, gt_end]
  bool camera_info = false;
  int width = 32, height = 24;
  // Small chunks, so that damage hits one chunk and the chunks before it stay readable.
  unsigned chunk_bytes = 4096;
  std::string compression = "lz4";       // the chunks': none, lz4 or bz2
};

// The pattern of frame k, CV_8UC3 BGR (or CV_8UC1 for mono8).
cv::Mat synthetic_image(int k, bool gray, int width, int height);
// The trajectory the ground truth samples: linear in position and yaw, so interpolation
// between samples is exact.
Eigen::Isometry3d truth_at(double t);
void write_bag(const SyntheticBag& spec);
// The bag's file size, and a copy cut to `bytes`; `corrupt_copy` overwrites 64 bytes at
// `offset` with 0xff.
std::size_t file_size(const std::string& path);
void truncated_copy(const std::string& from, const std::string& to, std::size_t bytes);
void corrupt_copy(const std::string& from, const std::string& to, std::size_t offset);

}  // namespace yolotag::bag::testing
