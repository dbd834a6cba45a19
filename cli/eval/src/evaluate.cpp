#include "yolotag_eval/evaluate.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "yolotag_eval/curve_distance.hpp"
#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/json_writer.hpp"

namespace yolotag::eval {

EvalResult evaluate(const Trajectory& est, const Trajectory& gt, const EvalOptions& options) {
  EvalResult r;
  r.est_name = est.name;
  r.gt_name = gt.name;
  r.options = options;
  r.n_est = est.size();
  r.n_est_valid = est.valid_count();
  r.n_gt = gt.size();
  if (r.n_est == 0) throw EvalError(est.name + ": the estimate has no samples");
  if (r.n_est_valid == 0)
    throw EvalError(est.name + ": no frame has a valid pose (availability 0); nothing to score");

  const PairedSamples pairs = pair_samples(est, gt, options.pairing);
  r.n_pairs = pairs.size();
  r.availability = est.has_valid_column
                       ? static_cast<double>(r.n_est_valid) / static_cast<double>(r.n_est)
                       : static_cast<double>(r.n_pairs) / static_cast<double>(r.n_gt);

  r.alignment = fit_alignment(pairs.est, pairs.gt, options.align);
  r.aligned = pairs;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    r.aligned.est[i] = r.alignment.apply(pairs.est[i]);
    r.aligned.est_yaw[i] = r.alignment.apply_yaw(pairs.est_yaw[i]);
  }

  r.error_3d = position_errors(r.aligned.est, r.aligned.gt, 3);
  r.error_2d = position_errors(r.aligned.est, r.aligned.gt, 2);
  r.ate_3d = error_stats(r.error_3d);
  r.ate_2d = error_stats(r.error_2d);
  if (r.aligned.has_yaw()) {
    r.error_yaw_deg = yaw_errors(r.aligned.est_yaw, r.aligned.gt_yaw);
    for (double& e : r.error_yaw_deg) e *= 180.0 / M_PI;
    r.yaw_deg = error_stats(r.error_yaw_deg);
  }
  if (r.aligned.has_time()) r.rpe = relative_pose_error(r.aligned, options.rpe_delta_s);

  // Curve distances: the whole sequences, every valid EST sample after alignment against
  // every valid GT sample, not just the pairs.
  for (const auto& s : est.samples) {
    if (!s.valid) continue;
    r.est_aligned.push_back(r.alignment.apply(s.position));
    r.est_aligned_t.push_back(s.t);
  }
  for (const auto& s : gt.samples) {
    if (!s.valid) continue;
    r.gt_positions.push_back(s.position);
    r.gt_t.push_back(s.t);
  }
  r.hausdorff_3d = hausdorff(r.est_aligned, r.gt_positions);
  r.frechet_3d = discrete_frechet(r.est_aligned, r.gt_positions);
  const auto e2 = flatten_xy(r.est_aligned), g2 = flatten_xy(r.gt_positions);
  r.hausdorff_2d = hausdorff(e2, g2);
  r.frechet_2d = discrete_frechet(e2, g2);
  return r;
}


std::string EvalResult::to_json(int indent) const {
  JsonWriter w(indent);
  w.begin_object();
  w.field("est", est_name).field("gt", gt_name);
  w.field("align", to_string(options.align)).field("pairing", to_string(options.pairing.mode));
  if (options.pairing.mode == Pairing::kTime) w.field("max_dt", options.pairing.max_dt);
  w.field("n_est", n_est).field("n_est_valid", n_est_valid).field("n_gt", n_gt).field("n_pairs", n_pairs);
  w.field("availability", availability);
  w.field("ate_rmse_2d", ate_2d.rmse).field("ate_rmse_3d", ate_3d.rmse);
  w.field("ate_mean_2d", ate_2d.mean).field("ate_mean_3d", ate_3d.mean);
  w.field("ate_median_2d", ate_2d.median).field("ate_median_3d", ate_3d.median);
  w.field("max_error_2d", ate_2d.max).field("max_error_3d", ate_3d.max);
  w.field("yaw_rmse_deg", yaw_deg.rmse).field("yaw_max_deg", yaw_deg.max);
  w.field("hausdorff_2d", hausdorff_2d).field("hausdorff_3d", hausdorff_3d);
  w.field("frechet_2d", frechet_2d).field("frechet_3d", frechet_3d);
  w.field("rpe_delta_s", options.rpe_delta_s);
  if (rpe) {
    w.field("rpe_n", rpe->trans.n).field("rpe_trans_rmse", rpe->trans.rmse)
        .field("rpe_yaw_rmse_deg", rpe->yaw_deg.rmse);
  } else {
    w.field("rpe_n", 0).key("rpe_trans_rmse").null().key("rpe_yaw_rmse_deg").null();
  }
  w.key("alignment").begin_object();
  w.field("mode", to_string(alignment.mode)).field("scale", alignment.scale)
      .field("yaw_deg", alignment.yaw() * 180.0 / M_PI);
  w.field_numbers("translation", {alignment.translation.x(), alignment.translation.y(),
                                  alignment.translation.z()});
  std::vector<double> rot;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) rot.push_back(alignment.rotation(i, j));
  w.field_numbers("rotation_row_major", rot);
  w.end_object();
  if (detection) {
    const auto& d = *detection;
    w.key("detection").begin_object();
    w.field("min_iou", d.min_iou).field("n_gt", d.n_gt).field("n_detections", d.n_detections)
        .field("matched", d.matched).field("wrong_id", d.wrong_id).field("recall", d.recall)
        .field("precision", d.precision).field("corner_mean_px", d.corner_mean_px)
        .field("corner_rmse_px", d.corner_rmse_px).field("corner_max_px", d.corner_max_px);
    w.end_object();
  }
  w.end_object();
  return w.str();
}

std::string EvalResult::to_text() const {
  std::ostringstream o;
  char buf[256];
  o << "estimate     " << est_name << "\nground truth " << gt_name << "\n";
  std::snprintf(buf, sizeof buf, "align %s, pairing %s: %zu pairs (EST %zu rows, %zu valid; GT %zu)\n",
                to_string(options.align), to_string(options.pairing.mode), n_pairs, n_est,
                n_est_valid, n_gt);
  o << buf;
  auto line = [&](const char* name, double v, const char* unit) {
    if (std::isnan(v)) std::snprintf(buf, sizeof buf, "  %-22s %10s\n", name, "n/a");
    else std::snprintf(buf, sizeof buf, "  %-22s %10.4f %s\n", name, v, unit);
    o << buf;
  };
  line("availability", availability, "");
  line("ATE RMSE 2-D", ate_2d.rmse, "m");
  line("ATE RMSE 3-D", ate_3d.rmse, "m");
  line("ATE median 3-D", ate_3d.median, "m");
  line("max error 3-D", ate_3d.max, "m");
  line("yaw RMSE", yaw_deg.rmse, "deg");
  line("Hausdorff 2-D", hausdorff_2d, "m");
  line("Hausdorff 3-D", hausdorff_3d, "m");
  line("Frechet 2-D", frechet_2d, "m");
  line("Frechet 3-D", frechet_3d, "m");
  // The label carries the interval actually used (--rpe-delta).
  char rpe_trans[64], rpe_yaw[64];
  std::snprintf(rpe_trans, sizeof rpe_trans, "RPE trans RMSE (%g s)", options.rpe_delta_s);
  std::snprintf(rpe_yaw, sizeof rpe_yaw, "RPE yaw RMSE (%g s)", options.rpe_delta_s);
  line(rpe_trans, rpe ? rpe->trans.rmse : kNaN, "m");
  line(rpe_yaw, rpe ? rpe->yaw_deg.rmse : kNaN, "deg");
  if (detection) {
    line("detection recall", detection->recall, "");
    line("detection precision", detection->precision, "");
    line("corner error mean", detection->corner_mean_px, "px");
  }
  return o.str();
}

void write_pairs_csv(const EvalResult& r, std::ostream& out) {
  out << "t,gt_x,gt_y,gt_z,est_x,est_y,est_z,err_2d,err_3d,err_yaw_deg\n";
  char buf[320];
  for (std::size_t i = 0; i < r.aligned.size(); ++i) {
    const auto& g = r.aligned.gt[i];
    const auto& e = r.aligned.est[i];
    const double yaw = r.error_yaw_deg.empty() ? kNaN : r.error_yaw_deg[i];
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                  r.aligned.t[i], g.x(), g.y(), g.z(), e.x(), e.y(), e.z(), r.error_2d[i],
                  r.error_3d[i], yaw);
    out << buf;
  }
}

void write_curves_csv(const EvalResult& r, std::ostream& out) {
  out << "which,t,x,y,z\n";
  char buf[256];
  for (std::size_t i = 0; i < r.gt_positions.size(); ++i) {
    const auto& p = r.gt_positions[i];
    std::snprintf(buf, sizeof buf, "gt,%.9g,%.9g,%.9g,%.9g\n", r.gt_t[i], p.x(), p.y(), p.z());
    out << buf;
  }
  for (std::size_t i = 0; i < r.est_aligned.size(); ++i) {
    const auto& p = r.est_aligned[i];
    std::snprintf(buf, sizeof buf, "est,%.9g,%.9g,%.9g,%.9g\n", r.est_aligned_t[i], p.x(), p.y(), p.z());
    out << buf;
  }
}

}  // namespace yolotag::eval
