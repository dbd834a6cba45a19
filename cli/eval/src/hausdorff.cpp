#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "yolotag_eval/curve_distance.hpp"
#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

namespace {

// A fixed visiting order: the early break is fastest when the points are not visited along
// the curve (neighbours along a curve all have similar distances). The result does not
// depend on the order.
std::vector<std::uint32_t> shuffled_order(std::size_t n, std::uint64_t seed) {
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  std::uint64_t state = seed;
  for (std::size_t i = n; i > 1; --i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // LCG (Knuth MMIX)
    const std::size_t j = static_cast<std::size_t>((state >> 33) % i);
    std::swap(idx[i - 1], idx[j]);
  }
  return idx;
}

}  // namespace

double directed_hausdorff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  if (a.empty() || b.empty()) throw EvalError("Hausdorff distance of an empty point sequence");
  const auto ia = shuffled_order(a.size(), 0x9e3779b97f4a7c15ULL);
  const auto ib = shuffled_order(b.size(), 0xd1b54a32d192ed03ULL);
  double cmax = 0.0;  // squared
  for (std::uint32_t i : ia) {
    const Eigen::Vector3d& p = a[i];
    double cmin = std::numeric_limits<double>::infinity();
    bool broke = false;
    for (std::uint32_t j : ib) {
      const double d = (p - b[j]).squaredNorm();
      if (d < cmax) {  // p cannot raise the maximum: stop scanning B for it
        broke = true;
        break;
      }
      cmin = std::min(cmin, d);
    }
    if (!broke && cmin > cmax) cmax = cmin;
  }
  return std::sqrt(cmax);
}

double hausdorff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

std::vector<Eigen::Vector3d> flatten_xy(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out(points);
  for (auto& p : out) p.z() = 0.0;
  return out;
}

}  // namespace yolotag::eval
