#pragma once
// Per-pair error metrics on paired, aligned samples.
//
//   e_i (3-D)  = |est_i - gt_i|,  e_i (2-D) = the same on x-y only
//   ATE RMSE   = sqrt(mean e_i^2); also mean, median and max of e_i
//   yaw error  = wrap(est_yaw_i - gt_yaw_i) to (-pi, pi]
//   RPE(D)     for every pair i, j = the first pair with t_j >= t_i + D (skipped when
//                t_j - t_i > 1.5 D: a gap). With 4-DoF poses G = (g, gt_yaw),
//                P = (p, est_yaw):  dG = Rz(-gt_yaw_i)(g_j - g_i),  dP = Rz(-est_yaw_i)(p_j - p_i)
//                translational error |dP - dG|, yaw error wrap((ey_j - ey_i) - (gy_j - gy_i)).
//                Without yaw on both sides: |(p_j - p_i) - (g_j - g_i)|, no yaw part.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "yolotag_eval/pairing.hpp"

namespace yolotag::eval {

struct ErrorStats {
  std::size_t n = 0;
  double rmse = kNaN, mean = kNaN, median = kNaN, max = kNaN;
};
// Throws nothing; an empty input gives n = 0 and NaNs.
ErrorStats error_stats(const std::vector<double>& errors);

// |est_i - gt_i| over 3 or 2 (x-y) dimensions. Throws EvalError on mismatched lengths.
std::vector<double> position_errors(const std::vector<Eigen::Vector3d>& est,
                                    const std::vector<Eigen::Vector3d>& gt, int dims);
// Wrapped yaw differences, radians. Throws EvalError on mismatched lengths.
std::vector<double> yaw_errors(const std::vector<double>& est_yaw, const std::vector<double>& gt_yaw);

struct RpeResult {
  double delta_s = 1.0;
  ErrorStats trans;            // metres
  ErrorStats yaw_deg;          // degrees; n = 0 without yaw
};
// Throws EvalError when the pairs carry no timestamps.
RpeResult relative_pose_error(const PairedSamples& aligned, double delta_s);

}  // namespace yolotag::eval
