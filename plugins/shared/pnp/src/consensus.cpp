#include "yolotag/pnp/consensus.hpp"

namespace yolotag::pnp {

std::vector<double> marker_errors(const CameraPose& pose, const Correspondences& c, const CameraModel& camera) {
  std::vector<double> e;
  e.reserve(c.markers.size());
  for (const MarkerObservation& m : c.markers) {
    e.push_back(all_in_front(pose, m.world) ? rms_error(pose, m.world, m.pixels, camera) : 1e12);
  }
  return e;
}

std::vector<int> find_consensus(const Correspondences& c, const std::vector<CameraPose>& hypotheses,
                                const CameraModel& camera, double inlier_px) {
  std::vector<int> best;
  double best_error = 0.0;
  for (const CameraPose& h : hypotheses) {
    const auto errors = marker_errors(h, c, camera);
    std::vector<int> inliers;
    double total = 0.0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (errors[i] < inlier_px) {
        inliers.push_back(static_cast<int>(i));
        total += errors[i];
      }
    }
    if (inliers.size() > best.size() || (inliers.size() == best.size() && !inliers.empty() && total < best_error)) {
      best = std::move(inliers);
      best_error = total;
    }
  }
  return best;
}

}  // namespace yolotag::pnp
