#include "yolotag/pnp/correspondences.hpp"

#include <opencv2/calib3d.hpp>

namespace yolotag::pnp {

Correspondences build_correspondences(const std::vector<Detection>& detections, const LandmarkMap& map,
                                      const CameraModel& camera) {
  Correspondences out;
  std::vector<cv::Point2d> all_pixels;
  for (const Detection& d : detections) {
    const Landmark* lm = map.find(d.id);
    if (!lm) {
      ++out.unknown_ids;
      continue;
    }
    MarkerObservation m;
    m.id = d.id;
    const auto corners = lm->world_corners();
    for (int i = 0; i < 4; ++i) {
      m.world.emplace_back(corners[i].x(), corners[i].y(), corners[i].z());
      m.pixels.push_back(d.corners[i]);
      all_pixels.push_back(d.corners[i]);
    }
    out.markers.push_back(std::move(m));
  }
  if (all_pixels.empty()) return out;
  // One batched undistortion for all corners of the frame.
  std::vector<cv::Point2d> normalised;
  if (camera.has_distortion()) {
    cv::undistortPoints(all_pixels, normalised, cv::Mat(camera.K()), camera.distortion_mat(), cv::noArray(),
                        cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-12));
  } else {
    for (const auto& p : all_pixels) {
      const double y = (p.y - camera.cy()) / camera.fy();
      normalised.emplace_back((p.x - camera.cx() - camera.K()(0, 1) * y) / camera.fx(), y);
    }
  }
  std::size_t k = 0;
  for (MarkerObservation& m : out.markers) {
    for (int i = 0; i < 4; ++i) m.normalised.push_back(normalised[k++]);
  }
  return out;
}

PointSet points_of(const Correspondences& c, const std::vector<int>& marker_indices) {
  PointSet s;
  for (int i : marker_indices) {
    const MarkerObservation& m = c.markers[static_cast<std::size_t>(i)];
    s.world.insert(s.world.end(), m.world.begin(), m.world.end());
    s.pixels.insert(s.pixels.end(), m.pixels.begin(), m.pixels.end());
    s.normalised.insert(s.normalised.end(), m.normalised.begin(), m.normalised.end());
  }
  return s;
}

}  // namespace yolotag::pnp
