#pragma once
// A small exact renderer of AprilTag markers for tests and benchmarks: every output pixel is
// the mean of S x S sub-pixel rays (anti-aliasing by supersampling, n-rooks sample pattern),
// each ray undistorted
// through the camera model and intersected with the marker planes, the tag's cell looked up
// in the family's own image of the tag (libapriltag's apriltag_to_image, built from the code
// bits). Pixel convention: OpenCV's (pixel centres at integers), like the framework's.
//
// Marker geometry: the black square of width_at_border cells has the edge `size` of the
// landmark, centred on the marker origin, x right and y up as the family's image is seen
// upright, z out of the face. Outside the family's image, `margin_cells` of white paper
// surround the tag; beyond that is the background.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "yolotag/apriltag/tag_image.hpp"
#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"

namespace yolotag::apriltag {

struct RenderOptions {
  int supersample = 4;
  double background = 110.0;   // grey level of the wall
  double margin_cells = 1.5;   // white paper around the family's image, in cells
};

class TagRenderer {
 public:
  TagRenderer(const CameraModel& camera, RenderOptions options = {});

  // Renders every landmark of `map` (family `family`) seen from `world_from_camera` (the
  // camera's optical frame: x right, y down, z forward). CV_8UC1.
  cv::Mat render(const LandmarkMap& map, const std::string& family,
                 const Eigen::Isometry3d& world_from_camera) const;

 private:
  CameraModel camera_;
  RenderOptions options_;
  // Undistorted normalised ray (x/z, y/z) of every sub-pixel sample, row-major over the
  // supersampled image.
  std::vector<cv::Point2f> rays_;
  mutable std::map<std::pair<std::string, int>, TagImage> cache_;
};

}  // namespace yolotag::apriltag
