#pragma once
// The machinery the `epnp` and `ippe` solvers share: map lookup and correspondences, marker
// consensus, the method's solve, Levenberg-Marquardt refinement, the planar ambiguity rule,
// gating by reprojection error, the body pose through body_from_camera, covariance.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "yolotag/pnp/camera_pose.hpp"
#include "yolotag/pnp/correspondences.hpp"
#include "yolotag/pnp/pose_candidates.hpp"
#include "yolotag/detection.hpp"
#include "yolotag/params.hpp"
#include "yolotag/pose_estimate.hpp"
#include "yolotag/stage_context.hpp"

namespace yolotag::pnp {

struct SolverOptions {
  Method method = Method::kEpnp;
  bool refine = true;              // LM on all inlier corners
  bool reject_outliers = true;     // marker consensus
  double inlier_px = 4.0;          // marker inlier: RMS corner error below this
  double max_reproj_px = 3.0;      // gate on the final RMS corner error
  int min_markers = 1;             // fewer consistent markers: no pose
  double pixel_sigma = 0.3;        // floor of the corner noise for the covariance, px
  // Planar ambiguity (two solutions, e.g. IPPE's pair): the second is a real alternative when its error
  // is below ambiguity_ratio * max(best error, pixel_sigma); then the one nearer the previous
  // pose wins if that is not older than max_prev_age_s, else the lower error. (A prior towards
  // a level body was tried and made more wrong choices than the error alone: see the tests.)
  double ambiguity_ratio = 2.0;
  double max_prev_age_s = 1.0;
  bool planar_fallback = true;     // epnp: IPPE starts too for coplanar corners
};

// The parameters both solvers declare (`planar`: the ippe solver, without planar_fallback).
void add_common_params(ParamSchema& schema, bool planar);
SolverOptions read_options(const Params& params, Method method);

class PnpSolver {
 public:
  // Throws ConfigError when the context lacks the camera or the map.
  PnpSolver(SolverOptions options, const StageContext& context);
  PoseEstimate solve(double t, const std::vector<Detection>& detections);

 private:
  struct Result {
    CameraPose pose;
    double rms_px = 0.0;
    bool ok = false;
  };
  Result solve_markers(const Correspondences& c, const std::vector<int>& markers, double t);
  Candidate choose(std::vector<Candidate> candidates, double t) const;

  SolverOptions options_;
  std::shared_ptr<const CameraModel> camera_;
  std::shared_ptr<const LandmarkMap> map_;
  Eigen::Isometry3d body_from_camera_;
  StageContext context_;
  bool warned_not_coplanar_ = false;
  std::optional<CameraPose> previous_;
  double previous_t_ = 0.0;
};

}  // namespace yolotag::pnp
