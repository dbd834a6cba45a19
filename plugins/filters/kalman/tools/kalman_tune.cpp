// Fits the `kalman` filter's noise parameters to one recorded run by maximum likelihood of the
// innovations, and prints them as a filter YAML block.
//
//   yolotag-run P.yaml --set filter.plugin=kalman --set filter.record_path=/tmp/rec.csv
//   build/bin/kalman_tune /tmp/rec.csv [/tmp/rec2.csv ...] [--model constant_velocity|constant_acceleration]
//       [--gate 0] [--max-gap 0.5] [--no-pose-covariance] [--out block.yaml]
//       [--gt POSES.csv ...] [--objective likelihood|ate]
//
// --gt (once per record, same order): the run's csv sink file with its gt_* columns, row i of
// which is record row i. With it the tool reports each record's ATE and Hausdorff distance
// (3-D, as yolotag-eval with --align none) for the fitted parameters, and `--objective ate`
// fits the least 3-D ATE RMSE instead of the likelihood.
//
// --fit-gate CHI2 clips each step's NIS at CHI2 in the likelihood (a robust fit; default 0: not
// clipped, no gating while fitting). Clipping looks attractive against outliers but lets the fit
// buy a low process noise by "gating" real manoeuvres: fitted jointly on seed 0 of both eights
// with the clip at 18.47 it gated the rectangular eight's corners (163 poses) and reached 4.9 cm
// ATE there, against 0.4 cm unclipped (measured with 15 gated poses before a restart, the
// first design; the re-anchor after 3 came later).
//
// Parameters fitted (in log space, Nelder-Mead): process_xy, process_z, process_yaw_deg and,
// when the record carries the solver's covariances, covariance_scale; without covariances
// sigma_xy, sigma_z, sigma_yaw_deg instead. The objective is the innovations' negative log
// likelihood, sum 0.5 (log det S + NIS), or with --fit-gate the NIS clipped at it. Several
// records (e.g. seed 0 of each trajectory) are fitted jointly: the sum of their objectives.
// Nelder-Mead starts from three points (a quiet, the default and an agile drone) and keeps the
// best: with the clipped objective one start can end in a plateau where most poses are gated.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "kalman_core.hpp"
#include "yolotag_eval/curve_distance.hpp"
#include "yolotag_eval/trajectory_io.hpp"

using namespace yolotag::kalman;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Fit {
  Model model = Model::kConstantVelocity;
  bool ate = false;  // objective: least ATE against ground truth instead of max likelihood
  double gate = 0.0;       // written to the block; used for the ATE objective and the report
  double fit_gate = 0.0;   // clips the likelihood's NIS; 0: plain Gaussian likelihood
  double max_gap = 0.5;
  bool use_cov = true;
};

// p = log of: process_xy, process_z, process_yaw (rad), then covariance_scale, or sigma_xy,
// sigma_z, sigma_yaw (rad).
double nll(const std::vector<RecordRow>& rows, const Fit& fit, const std::vector<double>& p,
           int* n_gated = nullptr, double* mean_nis = nullptr) {
  Options o;
  o.model = fit.model;
  o.process_sigma = {std::exp(p[0]), std::exp(p[0]), std::exp(p[1]), std::exp(p[2])};
  o.gate_chi2 = fit.fit_gate;
  o.max_gap_s = fit.max_gap;
  NoiseOptions n;
  n.use_pose_covariance = fit.use_cov;
  if (fit.use_cov) {
    n.covariance_scale = std::exp(p[3]);
  } else {
    n.sigma = Vector4(std::exp(p[3]), std::exp(p[3]), std::exp(p[4]), std::exp(p[5]));
  }
  KalmanFilter f(o);
  double total = 0.0, nis = 0.0;
  int gated = 0, updates = 0;
  for (const RecordRow& r : rows) {
    if (!r.valid) continue;
    Measurement m;
    m.t = r.t;
    m.z = r.z;
    m.r = measurement_noise(n, r.has_cov ? &r.cov : nullptr);
    const Step& s = f.push(m);
    total += innovation_nll(s, fit.fit_gate);
    if (s.kind == StepKind::kGated) ++gated;
    if (s.kind == StepKind::kUpdate) {
      ++updates;
      nis += s.nis;
    }
  }
  if (n_gated) *n_gated = gated;
  if (mean_nis) *mean_nis = updates ? nis / updates : 0.0;
  return total;
}

Options options_of(const Fit& fit, const std::vector<double>& p, NoiseOptions* n) {
  Options o;
  o.model = fit.model;
  o.process_sigma = {std::exp(p[0]), std::exp(p[0]), std::exp(p[1]), std::exp(p[2])};
  o.gate_chi2 = fit.gate;
  o.max_gap_s = fit.max_gap;
  n->use_pose_covariance = fit.use_cov;
  if (fit.use_cov) {
    n->covariance_scale = std::exp(p[3]);
  } else {
    n->sigma = Vector4(std::exp(p[3]), std::exp(p[3]), std::exp(p[4]), std::exp(p[5]));
  }
  return o;
}

// The causal filter's output positions (x, y, z) on the valid rows, as the plugin gives them.
std::vector<Eigen::Vector3d> positions(const std::vector<RecordRow>& rows, const Fit& fit,
                                       const std::vector<double>& p, std::vector<std::size_t>* index) {
  NoiseOptions n;
  KalmanFilter f(options_of(fit, p, &n));
  std::vector<Eigen::Vector3d> out;
  index->clear();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].valid) continue;
    Measurement m;
    m.t = rows[i].t;
    m.z = rows[i].z;
    m.r = measurement_noise(n, rows[i].has_cov ? &rows[i].cov : nullptr);
    out.push_back(f.positions(f.push(m).x).head<3>());
    index->push_back(i);
  }
  return out;
}

struct GroundTruth {
  std::vector<Eigen::Vector3d> at_row;  // per record row (NaN where the row has none)
  std::vector<Eigen::Vector3d> all;     // every ground-truth sample, for the Hausdorff distance
};

double ate_rmse(const std::vector<RecordRow>& rows, const GroundTruth& gt, const Fit& fit,
                const std::vector<double>& p, double* hausdorff = nullptr) {
  std::vector<std::size_t> index;
  const auto est = positions(rows, fit, p, &index);
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const Eigen::Vector3d& g = gt.at_row[index[k]];
    if (!g.allFinite()) continue;
    sum += (est[k] - g).squaredNorm();
    ++n;
  }
  if (hausdorff) *hausdorff = yolotag::eval::hausdorff(est, gt.all);
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

// Nelder-Mead (Lagarias et al. 1998 coefficients), deterministic.
std::vector<double> nelder_mead(const std::function<double(const std::vector<double>&)>& f,
                                std::vector<double> x0, double step, int iterations) {
  const std::size_t n = x0.size();
  std::vector<std::vector<double>> s(n + 1, x0);
  for (std::size_t i = 0; i < n; ++i) s[i + 1][i] += step;
  std::vector<double> v(n + 1);
  for (std::size_t i = 0; i <= n; ++i) v[i] = f(s[i]);
  for (int it = 0; it < iterations; ++it) {
    std::vector<std::size_t> order(n + 1);
    for (std::size_t i = 0; i <= n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> v2;
    for (std::size_t i : order) {
      s2.push_back(s[i]);
      v2.push_back(v[i]);
    }
    s = s2;
    v = v2;
    if (std::abs(v[n] - v[0]) < 1e-6 * (1.0 + std::abs(v[0]))) break;
    std::vector<double> c(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < n; ++k) c[k] += s[i][k] / n;
    auto along = [&](double t) {
      std::vector<double> x(n);
      for (std::size_t k = 0; k < n; ++k) x[k] = c[k] + t * (s[n][k] - c[k]);
      return x;
    };
    const auto xr = along(-1.0);
    const double fr = f(xr);
    if (fr < v[0]) {
      const auto xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr) { s[n] = xe; v[n] = fe; } else { s[n] = xr; v[n] = fr; }
    } else if (fr < v[n - 1]) {
      s[n] = xr;
      v[n] = fr;
    } else {
      const auto xc = fr < v[n] ? along(-0.5) : along(0.5);
      const double fc = f(xc);
      if (fc < std::min(fr, v[n])) {
        s[n] = xc;
        v[n] = fc;
      } else {
        for (std::size_t i = 1; i <= n; ++i) {
          for (std::size_t k = 0; k < n; ++k) s[i][k] = s[0][k] + 0.5 * (s[i][k] - s[0][k]);
          v[i] = f(s[i]);
        }
      }
    }
  }
  std::size_t best = 0;
  for (std::size_t i = 1; i <= n; ++i)
    if (v[i] < v[best]) best = i;
  return s[best];
}

int usage() {
  std::fprintf(stderr,
               "usage: kalman_tune RECORD.csv [--model constant_velocity|constant_acceleration] "
               "[--gate CHI2] [--fit-gate CHI2] [--max-gap S] [--no-pose-covariance] [--out FILE] "
               "[--gt POSES.csv ...] [--objective likelihood|ate]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  Fit fit;
  std::vector<std::string> records;
  std::string out_path;
  std::vector<std::string> gt_paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0) {
      records.push_back(a);
      continue;
    }
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--model") {
        const std::string m = value();
        if (m == "constant_velocity") fit.model = Model::kConstantVelocity;
        else if (m == "constant_acceleration") fit.model = Model::kConstantAcceleration;
        else throw std::runtime_error("--model " + m + ": use constant_velocity or constant_acceleration");
      } else if (a == "--gate") {
        fit.gate = std::stod(value());
      } else if (a == "--fit-gate") {
        fit.fit_gate = std::stod(value());
      } else if (a == "--max-gap") {
        fit.max_gap = std::stod(value());
      } else if (a == "--no-pose-covariance") {
        fit.use_cov = false;
      } else if (a == "--gt") {
        gt_paths.push_back(value());
      } else if (a == "--objective") {
        const std::string m = value();
        if (m == "ate") fit.ate = true;
        else if (m != "likelihood") throw std::runtime_error("--objective " + m + ": use likelihood or ate");
      } else if (a == "--out") {
        out_path = value();
      } else {
        std::fprintf(stderr, "kalman_tune: unknown argument %s\n", a.c_str());
        return usage();
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kalman_tune: %s\n", e.what());
      return 2;
    }
  }
  if (records.empty()) return usage();
  std::vector<std::vector<RecordRow>> runs;
  std::size_t valid = 0, with_cov = 0;
  std::string names;
  for (const std::string& record : records) {
    try {
      runs.push_back(read_record(record));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kalman_tune: %s\n", e.what());
      return 2;
    }
    std::size_t v = 0;
    for (const auto& r : runs.back()) {
      v += r.valid;
      with_cov += r.valid && r.has_cov;
    }
    if (v < 20) {
      std::fprintf(stderr, "kalman_tune: %s: %zu valid poses; at least 20 are needed\n", record.c_str(), v);
      return 2;
    }
    valid += v;
    names += (names.empty() ? "" : " ") + record;
  }
  if (!gt_paths.empty() && gt_paths.size() != records.size()) {
    std::fprintf(stderr, "kalman_tune: %zu --gt files for %zu records: give one per record, in order\n",
                 gt_paths.size(), records.size());
    return 2;
  }
  if (fit.ate && gt_paths.empty()) {
    std::fprintf(stderr, "kalman_tune: --objective ate needs --gt POSES.csv for each record\n");
    return 2;
  }
  std::vector<GroundTruth> truths;
  for (std::size_t r = 0; r < gt_paths.size(); ++r) {
    try {
      const auto loaded = yolotag::eval::read_trajectory_file(gt_paths[r]);
      if (!loaded.ground_truth) throw std::runtime_error(gt_paths[r] + ": no gt_x, gt_y, gt_z columns");
      if (loaded.estimate.size() != runs[r].size()) {
        throw std::runtime_error(gt_paths[r] + ": " + std::to_string(loaded.estimate.size()) + " rows, record " +
                                 records[r] + " has " + std::to_string(runs[r].size()) + ": not the same run");
      }
      GroundTruth g;
      g.at_row.assign(runs[r].size(), Eigen::Vector3d::Constant(std::nan("")));
      // Ground-truth samples carry the row's time: match them to record rows by time.
      std::size_t k = 0;
      for (const auto& s : loaded.ground_truth->samples) {
        g.all.push_back(s.position);
        while (k < runs[r].size() && runs[r][k].t < s.t - 1e-6) ++k;
        if (k < runs[r].size() && std::abs(runs[r][k].t - s.t) <= 1e-6) g.at_row[k] = s.position;
      }
      truths.push_back(std::move(g));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kalman_tune: %s\n", e.what());
      return 2;
    }
  }
  if (fit.use_cov && with_cov < valid / 2) {
    std::fprintf(stderr, "kalman_tune: only %zu of %zu poses carry a covariance: fitting sigma_* instead\n",
                 with_cov, valid);
    fit.use_cov = false;
  }
  auto objective = [&](const std::vector<double>& p) {
    for (double v : p)
      if (std::abs(v) > 30.0) return 1e300;  // keeps the search in a sane range
    double total = 0.0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      total += fit.ate ? ate_rmse(runs[r], truths[r], fit, p) : nll(runs[r], fit, p);
    }
    return total;
  };
  std::vector<double> best;
  double best_value = 1e301;
  for (double agility : {0.1, 0.5, 2.0}) {
    std::vector<double> x0 = {std::log(agility), std::log(agility), std::log(60.0 * agility * kDeg)};
    if (fit.use_cov) {
      x0.push_back(0.0);
    } else {
      x0.insert(x0.end(), {std::log(0.01), std::log(0.03), std::log(0.5 * kDeg)});
    }
    // A restart from the first optimum: Nelder-Mead can stall on a flat valley.
    std::vector<double> x = nelder_mead(objective, x0, 1.0, 600);
    x = nelder_mead(objective, x, 0.3, 600);
    const double v = objective(x);
    if (v < best_value) {
      best_value = v;
      best = x;
    }
  }
  int gated = 0;
  double mean_nis = 0.0, value = 0.0;
  std::size_t updates_total = 0;
  double nis_weighted = 0.0;
  for (const auto& rows : runs) {
    int g = 0;
    double m = 0.0;
    value += nll(rows, fit, best, &g, &m);
    gated += g;
    std::size_t v = 0;
    for (const auto& r : rows) v += r.valid;
    nis_weighted += m * static_cast<double>(v);
    updates_total += v;
  }
  mean_nis = nis_weighted / static_cast<double>(updates_total);

  std::ostringstream y;
  y.precision(4);
  y << "# kalman_tune " << names << " (objective " << (fit.ate ? "ate" : "likelihood") << "): " << valid
    << " poses, fit gate " << fit.fit_gate << ", -log L " << value << ", mean NIS " << mean_nis << " (4 ideal), " << gated << " gated\n";
  for (std::size_t r = 0; r < truths.size(); ++r) {
    double h = 0.0;
    const double a = ate_rmse(runs[r], truths[r], fit, best, &h);
    y << "#   " << records[r] << ": ATE 3-D " << a << " m, Hausdorff 3-D " << h << " m\n";
  }
  y << "filter:\n  plugin: kalman\n  model: "
    << (fit.model == Model::kConstantVelocity ? "constant_velocity" : "constant_acceleration") << "\n";
  y << "  process_xy: " << std::exp(best[0]) << "\n  process_z: " << std::exp(best[1])
    << "\n  process_yaw_deg: " << std::exp(best[2]) / kDeg << "\n";
  if (fit.use_cov) {
    y << "  use_pose_covariance: true\n  covariance_scale: " << std::exp(best[3]) << "\n";
  } else {
    y << "  use_pose_covariance: false\n  sigma_xy: " << std::exp(best[3]) << "\n  sigma_z: "
      << std::exp(best[4]) << "\n  sigma_yaw_deg: " << std::exp(best[5]) / kDeg << "\n";
  }
  y << "  gate_chi2: " << fit.gate << "\n  max_gap_s: " << fit.max_gap << "\n";
  if (out_path.empty()) {
    std::cout << y.str();
  } else {
    std::ofstream o(out_path);
    o << y.str();
    if (!o) {
      std::fprintf(stderr, "kalman_tune: cannot write %s\n", out_path.c_str());
      return 1;
    }
    std::cerr << y.str();
  }
  return 0;
}
