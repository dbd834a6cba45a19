#include "yolotag_eval/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

namespace {

// Continued fraction of the regularised incomplete beta function (Numerical Recipes' betacf).
double beta_cf(double a, double b, double x) {
  const double tiny = 1e-300;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::abs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a - 1 + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1 + m2));
    d = 1 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < 1e-15) break;
  }
  return h;
}

double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log(1 - x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_cf(a, b, x) / a;
  return 1 - front * beta_cf(b, a, 1 - x) / b;
}

}  // namespace

double student_t_cdf(double t, double dof) {
  const double tail = 0.5 * incomplete_beta(dof / 2, 0.5, dof / (dof + t * t));
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw EvalError("student_t_quantile: p must be in (0, 1)");
  double lo = -1e6, hi = 1e6;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::size_t automatic_block_length(const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n < 8) return 1;
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  const std::size_t max_lag = std::min<std::size_t>(n - 1, static_cast<std::size_t>(2 * std::sqrt(static_cast<double>(n))) + 200);
  std::vector<double> r(max_lag + 1, 0.0);  // autocovariances
  for (std::size_t k = 0; k <= max_lag; ++k) {
    double s = 0;
    for (std::size_t i = k; i < n; ++i) s += (x[i] - mean) * (x[i - k] - mean);
    r[k] = s / static_cast<double>(n);
  }
  if (!(r[0] > 0)) return 1;  // a constant difference: any block gives the same answer
  // m: the first lag after which K_N consecutive autocorrelations are insignificant.
  const double logn = std::log10(static_cast<double>(n));
  const double threshold = 2.0 * std::sqrt(logn / static_cast<double>(n));
  const std::size_t kn = std::max<std::size_t>(5, static_cast<std::size_t>(std::sqrt(logn)));
  std::size_t m = max_lag;
  for (std::size_t k = 1; k + kn <= max_lag; ++k) {
    bool quiet = true;
    for (std::size_t j = 0; j < kn && quiet; ++j) quiet = std::abs(r[k + j] / r[0]) < threshold;
    if (quiet) {
      m = k - 1;
      break;
    }
  }
  const std::size_t big_m = std::min(max_lag, std::max<std::size_t>(1, 2 * m));
  auto flat_top = [](double t) {
    t = std::abs(t);
    return t <= 0.5 ? 1.0 : (t <= 1.0 ? 2.0 * (1.0 - t) : 0.0);
  };
  double g = 0, g0 = r[0];
  for (std::size_t k = 1; k <= big_m; ++k) {
    const double w = flat_top(static_cast<double>(k) / static_cast<double>(big_m));
    g += 2.0 * w * static_cast<double>(k) * r[k];
    g0 += 2.0 * w * r[k];
  }
  const double d = (4.0 / 3.0) * g0 * g0;
  if (!(d > 0)) return 1;
  const double b = std::cbrt(2.0 * g * g / d) * std::cbrt(static_cast<double>(n));
  return std::clamp<std::size_t>(static_cast<std::size_t>(std::ceil(b)), 1, n / 2);
}

BootstrapResult paired_block_bootstrap(const std::vector<PairedSeries>& series,
                                       const BootstrapOptions& options) {
  BootstrapResult r;
  double sa = 0, sb = 0;
  for (std::size_t s = 0; s < series.size(); ++s) {
    const auto& p = series[s];
    if (p.a.size() != p.b.size())
      throw EvalError("bootstrap: series " + std::to_string(s) + " has " + std::to_string(p.a.size()) +
                      " errors for A but " + std::to_string(p.b.size()) + " for B");
    for (std::size_t k = 0; k < p.a.size(); ++k) {
      sa += p.a[k] * p.a[k];
      sb += p.b[k] * p.b[k];
    }
    r.n += p.a.size();
  }
  if (r.n == 0) throw EvalError("bootstrap: no paired errors (the configurations share no frame)");
  if (options.resamples < 10) throw EvalError("bootstrap: resamples must be >= 10");
  std::vector<std::size_t> blocks;
  double block_sum = 0;
  for (const auto& p : series) {
    std::size_t b = options.block;
    if (b == 0) {
      std::vector<double> d(p.a.size());
      for (std::size_t k = 0; k < d.size(); ++k) d[k] = p.b[k] * p.b[k] - p.a[k] * p.a[k];
      b = 2 * automatic_block_length(d);
    }
    b = std::max<std::size_t>(1, std::min(b, std::max<std::size_t>(1, p.a.size() / 2)));
    blocks.push_back(b);
    r.blocks += static_cast<double>(p.a.size()) / static_cast<double>(b);
    block_sum += static_cast<double>(b) * static_cast<double>(p.a.size());
  }
  r.block = block_sum / static_cast<double>(r.n);
  const double n = static_cast<double>(r.n);
  r.rmse_a = std::sqrt(sa / n);
  r.rmse_b = std::sqrt(sb / n);
  r.diff = r.rmse_b - r.rmse_a;

  std::mt19937_64 rng(options.seed);
  std::vector<double> diffs(options.resamples);
  for (std::size_t it = 0; it < options.resamples; ++it) {
    double ra = 0, rb = 0;
    for (std::size_t si = 0; si < series.size(); ++si) {
      const auto& p = series[si];
      const std::size_t len = p.a.size();
      if (len == 0) continue;
      const std::size_t block = blocks[si];
      std::uniform_int_distribution<std::size_t> start(0, len - block);
      for (std::size_t filled = 0; filled < len;) {
        const std::size_t s0 = start(rng);
        const std::size_t take = std::min(block, len - filled);
        for (std::size_t k = s0; k < s0 + take; ++k) {
          ra += p.a[k] * p.a[k];
          rb += p.b[k] * p.b[k];
        }
        filled += take;
      }
    }
    diffs[it] = std::sqrt(rb / n) - std::sqrt(ra / n);
  }
  double mean = 0;
  for (double d : diffs) mean += d;
  mean /= static_cast<double>(diffs.size());
  double var = 0;
  for (double d : diffs) var += (d - mean) * (d - mean);
  r.std_error = std::sqrt(var / static_cast<double>(diffs.size() - 1));
  const double dof = std::max(1.0, std::floor(r.blocks) - 1.0);
  const double t = student_t_quantile(0.5 + options.confidence / 2.0, dof);
  r.ci_low = r.diff - t * r.std_error;
  r.ci_high = r.diff + t * r.std_error;
  if (r.std_error > 0) r.p_value = 2.0 * (1.0 - student_t_cdf(std::abs(r.diff) / r.std_error, dof));
  else r.p_value = r.diff == 0.0 ? 1.0 : 0.0;
  r.significant = r.ci_low > 0.0 || r.ci_high < 0.0;
  return r;
}

}  // namespace yolotag::eval
