#pragma once
// Candidate camera poses from one point set: EPnP (one solution) or IPPE (the two solutions of
// the planar ambiguity), optionally refined by Levenberg-Marquardt on the pixel residuals.

#include <vector>

#include "yolotag/pnp/camera_pose.hpp"
#include "yolotag/pnp/correspondences.hpp"

namespace yolotag::pnp {

enum class Method { kEpnp, kIppe };

struct Candidate {
  CameraPose pose;
  double rms_px = 0.0;  // over the point set, with distortion
};

// The method's solutions on the undistorted points (pinhole with K = I); empty when the
// solver fails. IPPE needs coplanar points (see coplanar()).
std::vector<CameraPose> solve_method(Method method, const PointSet& points);

// Levenberg-Marquardt on the distorted pixels (the exact camera model).
CameraPose refine_lm(const CameraPose& start, const PointSet& points, const CameraModel& camera);

// True when every point lies within `tolerance` metres of the best-fit plane.
bool coplanar(const std::vector<cv::Point3d>& world, double tolerance = 1e-3);

}  // namespace yolotag::pnp
