#pragma once
// 2-D/3-D correspondences of one frame: the four corners of every detected marker that the
// map knows, against the marker's corners in the world. Markers not in the map are ignored.

#include <vector>

#include <opencv2/core/types.hpp>

#include "yolotag/camera_model.hpp"
#include "yolotag/detection.hpp"
#include "yolotag/landmark_map.hpp"

namespace yolotag::pnp {

struct MarkerObservation {
  int id = -1;
  std::vector<cv::Point3d> world;       // 4 corners, framework order
  std::vector<cv::Point2d> pixels;      // as detected (distorted)
  std::vector<cv::Point2d> normalised;  // undistorted, (x/z, y/z)
};

struct Correspondences {
  std::vector<MarkerObservation> markers;
  int unknown_ids = 0;  // detections whose id the map lacks

  bool empty() const { return markers.empty(); }
};

Correspondences build_correspondences(const std::vector<Detection>& detections, const LandmarkMap& map,
                                      const CameraModel& camera);

// The selected markers' points, concatenated in marker order.
struct PointSet {
  std::vector<cv::Point3d> world;
  std::vector<cv::Point2d> pixels;
  std::vector<cv::Point2d> normalised;
};
PointSet points_of(const Correspondences& c, const std::vector<int>& marker_indices);

}  // namespace yolotag::pnp
