#include "yolotag_eval/bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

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
  if (options.block == 0 || options.resamples < 10)
    throw EvalError("bootstrap: block must be >= 1 and resamples >= 10");
  const double n = static_cast<double>(r.n);
  r.rmse_a = std::sqrt(sa / n);
  r.rmse_b = std::sqrt(sb / n);
  r.diff = r.rmse_b - r.rmse_a;

  std::mt19937_64 rng(options.seed);
  std::vector<double> diffs(options.resamples);
  for (std::size_t it = 0; it < options.resamples; ++it) {
    double ra = 0, rb = 0;
    for (const auto& p : series) {
      const std::size_t len = p.a.size();
      if (len == 0) continue;
      const std::size_t block = std::min(options.block, len);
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
  std::sort(diffs.begin(), diffs.end());
  const double tail = (1.0 - options.confidence) / 2.0;
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(diffs.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(pos));
    const std::size_t j = std::min(i + 1, diffs.size() - 1);
    return diffs[i] + (pos - static_cast<double>(i)) * (diffs[j] - diffs[i]);
  };
  r.ci_low = quantile(tail);
  r.ci_high = quantile(1.0 - tail);
  const double le = static_cast<double>(std::upper_bound(diffs.begin(), diffs.end(), 0.0) - diffs.begin());
  const double ge = static_cast<double>(diffs.end() - std::lower_bound(diffs.begin(), diffs.end(), 0.0));
  const double m = static_cast<double>(diffs.size());
  r.p_value = std::min(1.0, 2.0 * std::max(1.0, std::min(le, ge)) / m);
  r.significant = r.ci_low > 0.0 || r.ci_high < 0.0;
  return r;
}

}  // namespace yolotag::eval
