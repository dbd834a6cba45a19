// Fits the `kalman` filter's noise parameters to one recorded run by maximum likelihood of the
// innovations, and prints them as a filter YAML block.
//
//   yolotag-run P.yaml --set filter.plugin=kalman --set filter.record_path=/tmp/rec.csv
//   build/bin/kalman_tune /tmp/rec.csv [--model constant_velocity|constant_acceleration]
//       [--gate 18.47] [--max-gap 0.5] [--no-pose-covariance] [--out block.yaml]
//
// Parameters fitted (in log space, Nelder-Mead): process_xy, process_z, process_yaw_deg and,
// when the record carries the solver's covariances, covariance_scale; without covariances
// sigma_xy, sigma_z, sigma_yaw_deg instead. The objective is the innovations' negative log
// likelihood, sum 0.5 (log det S + min(NIS, gate)): clipped at the gate so that outliers count
// as a measurement on the gate and the fit can neither chase them nor win by gating.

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

using namespace yolotag::kalman;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Fit {
  Model model = Model::kConstantVelocity;
  double gate = 18.47;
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
  o.gate_chi2 = fit.gate;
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
    total += innovation_nll(s, fit.gate);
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
               "[--gate CHI2] [--max-gap S] [--no-pose-covariance] [--out FILE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  Fit fit;
  std::string record = argv[1], out_path;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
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
      } else if (a == "--max-gap") {
        fit.max_gap = std::stod(value());
      } else if (a == "--no-pose-covariance") {
        fit.use_cov = false;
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
  std::vector<RecordRow> rows;
  try {
    rows = read_record(record);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kalman_tune: %s\n", e.what());
    return 2;
  }
  std::size_t valid = 0, with_cov = 0;
  for (const auto& r : rows) {
    valid += r.valid;
    with_cov += r.valid && r.has_cov;
  }
  if (valid < 20) {
    std::fprintf(stderr, "kalman_tune: %s: %zu valid poses; at least 20 are needed\n", record.c_str(), valid);
    return 2;
  }
  if (fit.use_cov && with_cov < valid / 2) {
    std::fprintf(stderr, "kalman_tune: only %zu of %zu poses carry a covariance: fitting sigma_* instead\n",
                 with_cov, valid);
    fit.use_cov = false;
  }
  std::vector<double> x0 = {std::log(0.5), std::log(0.5), std::log(30.0 * kDeg)};
  if (fit.use_cov) {
    x0.push_back(0.0);
  } else {
    x0.insert(x0.end(), {std::log(0.01), std::log(0.03), std::log(0.5 * kDeg)});
  }
  auto objective = [&](const std::vector<double>& p) {
    for (double v : p)
      if (std::abs(v) > 30.0) return 1e300;  // keeps the search in a sane range
    return nll(rows, fit, p);
  };
  // Two restarts from the first optimum: Nelder-Mead can stall on a flat valley.
  std::vector<double> best = nelder_mead(objective, x0, 1.0, 600);
  best = nelder_mead(objective, best, 0.3, 600);
  int gated = 0;
  double mean_nis = 0.0;
  const double value = nll(rows, fit, best, &gated, &mean_nis);

  std::ostringstream y;
  y.precision(4);
  y << "# kalman_tune " << record << ": " << valid << " poses, -log L " << value << ", mean NIS "
    << mean_nis << " (4 ideal), " << gated << " gated\n";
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
