#pragma once
// Least-squares alignment of an estimate onto ground truth (Umeyama 1991), never with a
// reflection. Fitted on paired samples, then applied to the whole estimate.
//
//   none: identity.
//   se2:  4-DoF: rotation about z, translation in x-y, and a z offset. The x-y part is a
//         2-D Umeyama fit; the z offset is the mean z difference (the two decouple).
//   se3:  rotation and translation.
//   sim3: rotation, translation and one scale.
// The fit minimises sum_i |gt_i - (s R est_i + t)|^2.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace yolotag::eval {

enum class AlignMode { kNone, kSe2, kSe3, kSim3 };
AlignMode parse_align_mode(const std::string& text);  // throws EvalError
const char* to_string(AlignMode mode);

struct Alignment {
  AlignMode mode = AlignMode::kNone;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (rotation * p) + translation; }
  // Heading after the alignment: yaw of R * Rz(yaw). NaN stays NaN.
  double apply_yaw(double yaw) const;
  // Rotation angle about z (for se2 the whole rotation), radians.
  double yaw() const;
};

// Throws EvalError when the sizes differ or there are too few pairs for the mode (se2: 2,
// se3/sim3: 3) or the estimate has no spread (sim3).
Alignment fit_alignment(const std::vector<Eigen::Vector3d>& est,
                        const std::vector<Eigen::Vector3d>& gt, AlignMode mode);

}  // namespace yolotag::eval
