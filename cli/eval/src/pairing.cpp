#include "yolotag_eval/pairing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

Pairing parse_pairing(const std::string& text) {
  if (text == "time") return Pairing::kTime;
  if (text == "index") return Pairing::kIndex;
  throw EvalError("--pairing must be 'time' or 'index', not '" + text + "'");
}

const char* to_string(Pairing pairing) { return pairing == Pairing::kTime ? "time" : "index"; }

bool PairedSamples::has_yaw() const {
  if (gt.empty()) return false;
  for (std::size_t i = 0; i < gt.size(); ++i)
    if (std::isnan(est_yaw[i]) || std::isnan(gt_yaw[i])) return false;
  return true;
}

bool PairedSamples::has_time() const {
  if (t.empty()) return false;
  for (double v : t)
    if (!std::isfinite(v)) return false;
  return true;
}

namespace {

void push(PairedSamples& out, double t, const Eigen::Vector3d& e, double e_yaw,
          const TrajectorySample& g, std::size_t gi) {
  out.t.push_back(t);
  out.est.push_back(e);
  out.gt.push_back(g.position);
  out.est_yaw.push_back(e_yaw);
  out.gt_yaw.push_back(g.yaw);
  out.gt_index.push_back(gi);
}

PairedSamples pair_by_time(const Trajectory& est, const Trajectory& gt, double max_dt) {
  if (!est.has_time) throw EvalError(est.name + ": --pairing time needs timestamps (a 't' column)");
  if (!gt.has_time) throw EvalError(gt.name + ": --pairing time needs timestamps (a 't' column)");
  if (!(max_dt >= 0)) throw EvalError("--max-dt must be >= 0");
  // Both are sorted by time (the readers check it): walk GT with a cursor.
  const auto& g = gt.samples;
  std::vector<std::size_t> best_est(g.size(), std::numeric_limits<std::size_t>::max());
  std::vector<double> best_dt(g.size(), std::numeric_limits<double>::infinity());
  std::size_t k = 0;
  for (std::size_t j = 0; j < est.samples.size(); ++j) {
    const auto& e = est.samples[j];
    if (!e.valid) continue;
    while (k + 1 < g.size() && std::abs(g[k + 1].t - e.t) <= std::abs(g[k].t - e.t)) ++k;
    const double dt = std::abs(g[k].t - e.t);
    if (dt <= max_dt && dt < best_dt[k]) {
      best_dt[k] = dt;
      best_est[k] = j;
    }
  }
  PairedSamples out;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (best_est[i] == std::numeric_limits<std::size_t>::max() || !g[i].valid) continue;
    const auto& e = est.samples[best_est[i]];
    push(out, g[i].t, e.position, e.yaw, g[i], i);
  }
  return out;
}

PairedSamples pair_by_index(const Trajectory& est, const Trajectory& gt) {
  const std::size_t n_est = est.samples.size(), n_gt = gt.samples.size();
  if (n_est < 2 || n_gt < 2)
    throw EvalError("--pairing index needs at least 2 samples on each side (" + est.name + ": " +
                    std::to_string(n_est) + ", " + gt.name + ": " + std::to_string(n_gt) + ")");
  PairedSamples out;
  for (std::size_t i = 0; i < n_gt; ++i) {
    // Position of GT sample i on EST's row axis: u * (n_est - 1).
    const double pos = static_cast<double>(i) * static_cast<double>(n_est - 1) /
                       static_cast<double>(n_gt - 1);
    std::size_t j0 = static_cast<std::size_t>(std::floor(pos));
    if (j0 >= n_est - 1) j0 = n_est - 2;
    const double w = std::clamp(pos - static_cast<double>(j0), 0.0, 1.0);
    const auto& a = est.samples[j0];
    const auto& b = est.samples[j0 + 1];
    // A neighbour with no pose makes the interpolated value meaningless; one at weight 0
    // does not matter.
    if ((!a.valid && w < 1.0) || (!b.valid && w > 0.0)) continue;
    Eigen::Vector3d p;
    double yaw;
    if (w == 0.0) { p = a.position; yaw = a.yaw; }
    else if (w == 1.0) { p = b.position; yaw = b.yaw; }
    else {
      p = (1.0 - w) * a.position + w * b.position;
      yaw = wrap_angle(a.yaw + w * wrap_angle(b.yaw - a.yaw));
    }
    const auto& g = gt.samples[i];
    if (!g.valid) continue;
    double t = g.t;
    if (std::isnan(t) && est.has_time) t = (1.0 - w) * a.t + w * b.t;
    push(out, t, p, yaw, g, i);
  }
  return out;
}

}  // namespace

PairedSamples pair_samples(const Trajectory& est, const Trajectory& gt,
                           const PairingOptions& options) {
  if (gt.samples.empty()) throw EvalError(gt.name + ": the ground truth has no samples");
  PairedSamples out = options.mode == Pairing::kTime ? pair_by_time(est, gt, options.max_dt)
                                                     : pair_by_index(est, gt);
  if (out.size() == 0) {
    std::string why = options.mode == Pairing::kTime
                          ? "no valid EST sample lies within " + std::to_string(options.max_dt) +
                                " s of a GT sample (do the clocks match? try --max-dt or "
                                "--pairing index)"
                          : "no GT sample falls between two valid EST samples";
    throw EvalError("pairing " + est.name + " with " + gt.name + ": " + why);
  }
  return out;
}

}  // namespace yolotag::eval
