#pragma once
// Is configuration B's error different from A's? A paired moving-block bootstrap over
// per-frame errors.
//
// Both configurations ran on the same frames (same input, same seeds), so the errors come
// in pairs (a_k, b_k). Per-frame errors are strongly autocorrelated (a filter smears an
// error over many frames), so resampling single frames would overstate the evidence; we
// resample blocks of consecutive pairs (Künsch 1989), separately within each series (one
// series per seed: blocks never cross two runs), and recompute
//   diff = RMSE(b) - RMSE(a)
// on every resample. With s* the standard deviation of the resampled diffs and K the number
// of blocks (about the number of independent pieces of evidence), the interval is
//   diff +- t_{K-1} s*      (t_{K-1}: Student's t quantile, 97.5 % for 95 % confidence)
// and the difference is called significant when it excludes zero; p = 2 (1 - F_{K-1}(|diff| / s*)).
// The t quantile rather than the bootstrap percentiles: with few effective samples the
// percentile interval is too narrow (on AR(1) errors with rho = 0.97 it called a third of
// equal pairs different); the t form keeps the false-positive rate near the nominal 5 %.
//
// Block length: by default twice the rule of Politis & White (2004, with the correction of
// Patton, Politis & White 2009), applied per series to the per-frame differences
// b_k^2 - a_k^2: the stronger and longer their autocorrelation, the longer the blocks and
// the wider the interval. Capped at half the series.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace yolotag::eval {

struct PairedSeries {
  std::vector<double> a, b;  // same length: errors of A and of B on the same frames
};

struct BootstrapOptions {
  std::size_t block = 0;         // pairs per block; 0: chosen from the data (see above)
  std::size_t resamples = 2000;
  std::uint64_t seed = 1;        // fixed: the same data give the same verdict
  double confidence = 0.95;
};

struct BootstrapResult {
  std::size_t n = 0;             // pairs in all series
  double rmse_a = 0, rmse_b = 0;
  double diff = 0;               // rmse_b - rmse_a
  double ci_low = 0, ci_high = 0;
  double p_value = 1;
  double std_error = 0;          // s*, the bootstrap standard deviation of diff
  double blocks = 0;             // K
  bool significant = false;      // the interval excludes 0
  double block = 0;              // block length used (mean over series when chosen per series)
};

// The Politis–White block length for the moving-block bootstrap of the mean of `x` (the
// rule itself; the bootstrap uses twice this).
std::size_t automatic_block_length(const std::vector<double>& x);

// Student's t distribution with `dof` degrees of freedom: CDF and quantile.
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);

// Throws EvalError when a series has mismatched lengths or all series are empty.
BootstrapResult paired_block_bootstrap(const std::vector<PairedSeries>& series,
                                       const BootstrapOptions& options = {});

}  // namespace yolotag::eval
