#include "yolotag_eval/pose_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

ErrorStats error_stats(const std::vector<double>& errors) {
  ErrorStats s;
  s.n = errors.size();
  if (errors.empty()) return s;
  double sum = 0, sum2 = 0, mx = 0;
  for (double e : errors) {
    const double a = std::abs(e);
    sum += a;
    sum2 += a * a;
    mx = std::max(mx, a);
  }
  const double n = static_cast<double>(errors.size());
  s.rmse = std::sqrt(sum2 / n);
  s.mean = sum / n;
  s.max = mx;
  std::vector<double> sorted(errors.size());
  std::transform(errors.begin(), errors.end(), sorted.begin(), [](double e) { return std::abs(e); });
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  s.median = sorted[mid];
  if (sorted.size() % 2 == 0) {
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid));
    s.median = 0.5 * (s.median + lower);
  }
  return s;
}

std::vector<double> position_errors(const std::vector<Eigen::Vector3d>& est,
                                    const std::vector<Eigen::Vector3d>& gt, int dims) {
  if (est.size() != gt.size())
    throw EvalError("position errors: " + std::to_string(est.size()) + " estimates for " +
                    std::to_string(gt.size()) + " ground-truth samples");
  if (dims != 2 && dims != 3) throw EvalError("position errors: dims must be 2 or 3");
  std::vector<double> out(est.size());
  for (std::size_t i = 0; i < est.size(); ++i)
    out[i] = dims == 3 ? (est[i] - gt[i]).norm() : (est[i] - gt[i]).head<2>().norm();
  return out;
}

std::vector<double> yaw_errors(const std::vector<double>& est_yaw, const std::vector<double>& gt_yaw) {
  if (est_yaw.size() != gt_yaw.size())
    throw EvalError("yaw errors: " + std::to_string(est_yaw.size()) + " estimates for " +
                    std::to_string(gt_yaw.size()) + " ground-truth samples");
  std::vector<double> out(est_yaw.size());
  for (std::size_t i = 0; i < est_yaw.size(); ++i) out[i] = wrap_angle(est_yaw[i] - gt_yaw[i]);
  return out;
}

namespace {
Eigen::Vector3d in_heading_frame(const Eigen::Vector3d& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}
}  // namespace

RpeResult relative_pose_error(const PairedSamples& p, double delta_s) {
  if (!(delta_s > 0)) throw EvalError("RPE: delta must be > 0 s");
  if (!p.has_time()) throw EvalError("RPE needs timestamps on the paired samples");
  RpeResult r;
  r.delta_s = delta_s;
  const bool yaw = p.has_yaw();
  std::vector<double> trans, rot;
  std::size_t j = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    j = std::max(j, i + 1);
    while (j < p.size() && p.t[j] < p.t[i] + delta_s) ++j;
    if (j >= p.size()) break;
    if (p.t[j] - p.t[i] > 1.5 * delta_s) continue;  // a gap in the pairs: no 1-delta step here
    const Eigen::Vector3d dg = p.gt[j] - p.gt[i];
    const Eigen::Vector3d de = p.est[j] - p.est[i];
    if (yaw) {
      trans.push_back((in_heading_frame(de, p.est_yaw[i]) - in_heading_frame(dg, p.gt_yaw[i])).norm());
      rot.push_back(wrap_angle((p.est_yaw[j] - p.est_yaw[i]) - (p.gt_yaw[j] - p.gt_yaw[i])) * 180.0 / M_PI);
    } else {
      trans.push_back((de - dg).norm());
    }
  }
  r.trans = error_stats(trans);
  r.yaw_deg = error_stats(rot);
  return r;
}

}  // namespace yolotag::eval
