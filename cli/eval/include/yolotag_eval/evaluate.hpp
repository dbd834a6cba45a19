#pragma once
// One call that scores an estimate against ground truth: pairing, alignment, every metric.
// The definitions are in docs/evaluation.md.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "yolotag_eval/alignment.hpp"
#include "yolotag_eval/detection_metrics.hpp"
#include "yolotag_eval/pairing.hpp"
#include "yolotag_eval/pose_metrics.hpp"
#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval {

struct EvalOptions {
  AlignMode align = AlignMode::kNone;
  PairingOptions pairing;
  double rpe_delta_s = 1.0;
};

struct EvalResult {
  std::string est_name, gt_name;
  EvalOptions options;
  std::size_t n_est = 0;        // EST rows (frames), valid or not
  std::size_t n_est_valid = 0;  // EST rows with a pose
  std::size_t n_gt = 0;         // GT samples
  std::size_t n_pairs = 0;
  // Fraction of frames with a pose: valid / all EST rows when EST has a 'valid' column,
  // else paired GT samples / GT samples.
  double availability = kNaN;
  Alignment alignment;
  ErrorStats ate_3d, ate_2d;    // metres
  ErrorStats yaw_deg;           // n = 0 when a side has no yaw
  std::optional<RpeResult> rpe; // empty without timestamps
  double hausdorff_2d = kNaN, hausdorff_3d = kNaN, frechet_2d = kNaN, frechet_3d = kNaN;
  std::optional<DetectionScore> detection;

  // Per pair, after alignment: what plots and significance tests need.
  PairedSamples aligned;
  std::vector<double> error_3d, error_2d, error_yaw_deg;
  // Every valid EST sample after alignment (the sequence the curve distances use), with time.
  std::vector<Eigen::Vector3d> est_aligned;
  std::vector<double> est_aligned_t;
  std::vector<Eigen::Vector3d> gt_positions;
  std::vector<double> gt_t;

  // One JSON object with every scalar (nulls where a metric does not apply).
  std::string to_json(int indent = 2) const;
  // A short human-readable report.
  std::string to_text() const;
};

// Throws EvalError/InputError with the reason when the inputs cannot be scored.
EvalResult evaluate(const Trajectory& est, const Trajectory& gt, const EvalOptions& options);

// Per-pair table for plots: t,gt_x,gt_y,gt_z,est_x,est_y,est_z,err_2d,err_3d,err_yaw_deg.
void write_pairs_csv(const EvalResult& result, std::ostream& out);
// Full sequences for plots: which,t,x,y,z (which = gt | est).
void write_curves_csv(const EvalResult& result, std::ostream& out);

}  // namespace yolotag::eval
