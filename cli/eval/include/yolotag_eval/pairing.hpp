#pragma once
// Associating estimate samples with ground-truth samples.
//
// time:  each valid EST sample is paired with the GT sample nearest in time, if it lies
//        within `max_dt` seconds; a GT sample is used at most once (the closer EST sample
//        keeps it). Both trajectories need timestamps.
// index: for logs without usable timestamps that span the same interval. GT sample i sits
//        at u = i / (n_gt - 1), EST row j at u = j / (n_est - 1) (all rows, valid or not);
//        EST is interpolated linearly in u between the two valid samples around each GT u
//        (yaw along the shorter arc). GT samples outside the span of valid EST samples, or
//        whose two neighbouring EST rows are not both valid, stay unpaired.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval {

enum class Pairing { kTime, kIndex };
Pairing parse_pairing(const std::string& text);  // "time" | "index"; throws EvalError
const char* to_string(Pairing pairing);

struct PairedSamples {
  std::vector<double> t;                  // time of the pair (GT's; EST's when GT has none)
  std::vector<Eigen::Vector3d> est, gt;   // positions
  std::vector<double> est_yaw, gt_yaw;    // radians; NaN when a side has no yaw
  std::vector<std::size_t> gt_index;      // index of the GT sample in its trajectory
  std::size_t size() const { return gt.size(); }
  bool has_yaw() const;                   // both sides have a yaw for every pair
  bool has_time() const;                  // every pair has a finite time
};

struct PairingOptions {
  Pairing mode = Pairing::kTime;
  double max_dt = 0.01;  // seconds, time pairing only
};

// Throws EvalError when pairing is impossible (no timestamps for time pairing, fewer than
// two samples for index pairing) or when no pair results.
PairedSamples pair_samples(const Trajectory& est, const Trajectory& gt, const PairingOptions& options);

}  // namespace yolotag::eval
