#pragma once
// Is configuration B's error different from A's? A paired moving-block bootstrap over
// per-frame errors.
//
// Both configurations ran on the same frames (same input, same seeds), so the errors come
// in pairs (a_k, b_k). Per-frame errors are strongly autocorrelated (a filter smears an
// error over many frames), so resampling single frames would overstate the evidence; we
// resample blocks of `block` consecutive pairs (Künsch 1989), separately within each
// series (one series per seed: blocks never cross two runs), and recompute
//   diff = RMSE(b) - RMSE(a)
// on every resample. The 95 % interval is the 2.5/97.5 percentiles of the resampled
// diffs; the difference is called significant when the interval excludes zero. The
// p-value is the two-sided percentile p-value 2 min(P(diff* <= 0), P(diff* >= 0)).

#include <cstddef>
#include <cstdint>
#include <vector>

namespace yolotag::eval {

struct PairedSeries {
  std::vector<double> a, b;  // same length: errors of A and of B on the same frames
};

struct BootstrapOptions {
  std::size_t block = 30;        // pairs per block (1 s at 30 FPS)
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
  bool significant = false;      // the interval excludes 0
};

// Throws EvalError when a series has mismatched lengths or all series are empty.
BootstrapResult paired_block_bootstrap(const std::vector<PairedSeries>& series,
                                       const BootstrapOptions& options = {});

}  // namespace yolotag::eval
