#pragma once
// Fast projection of world points through a camera pose and the plumb_bob model (the same
// equations as CameraModel::project), for the inner loops of refinement and scoring, where
// cv::projectPoints' general machinery costs tens of microseconds per call.

#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

#include "yolotag/pnp/camera_pose.hpp"
#include "yolotag/camera_model.hpp"

namespace yolotag::pnp {

// Residuals (projected - observed), x and y interleaved, into `r` (resized to 2N). Points at
// or behind the camera get a large residual so that no minimiser goes there.
void project_residuals(const CameraPose& pose, const std::vector<cv::Point3d>& world,
                       const std::vector<cv::Point2d>& pixels, const CameraModel& camera, Eigen::VectorXd* r);

}  // namespace yolotag::pnp
