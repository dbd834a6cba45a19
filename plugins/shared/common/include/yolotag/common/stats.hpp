#pragma once
// Summary statistics of samples (timings, errors) as the tools report them.

#include <vector>

namespace yolotag::common {

// NaN for no samples.
double mean(const std::vector<double>& v);
// Nearest-rank percentile, p in [0, 1]: the sample at rank round(p * (n - 1)) of the sorted
// samples; NaN for no samples.
double percentile(std::vector<double> v, double p);

}  // namespace yolotag::common
