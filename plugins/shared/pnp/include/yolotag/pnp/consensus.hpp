#pragma once
// Robustness to bad markers (a wrong id, a corner caught on clutter): marker-level consensus.
// Each hypothesis (every marker's own IPPE solutions, and the solve over all markers) is scored
// by how many markers it explains (RMS corner error under `inlier_px`); the best explains most
// markers with the least error. With at most a few dozen markers this is exhaustive, so there
// is nothing random about it.

#include <vector>

#include "yolotag/pnp/camera_pose.hpp"
#include "yolotag/pnp/correspondences.hpp"

namespace yolotag::pnp {

// RMS corner error of every marker under `pose`.
std::vector<double> marker_errors(const CameraPose& pose, const Correspondences& c, const CameraModel& camera);

// Indices of the markers within `inlier_px` under the best of `hypotheses`; empty when no
// hypothesis explains any marker.
std::vector<int> find_consensus(const Correspondences& c, const std::vector<CameraPose>& hypotheses,
                                const CameraModel& camera, double inlier_px);

}  // namespace yolotag::pnp
