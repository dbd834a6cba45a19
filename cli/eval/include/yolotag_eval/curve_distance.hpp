#pragma once
// Distances between two whole point sequences (curves), after any alignment.
//
// Hausdorff:  h(A, B) = max_{a in A} min_{b in B} |a - b|   (directed)
//             H(A, B) = max(h(A, B), h(B, A))                (symmetric)
//   computed exactly with the early-break scan of Taha & Hanbury (2015) on a fixed
//   pseudo-random visiting order, the algorithm of scipy.spatial.distance.directed_hausdorff.
// Discrete Fréchet (Eiter & Mannila 1994): the smallest, over all monotone couplings of the
//   two sequences that start at (0, 0) and end at (n-1, m-1), of the largest distance of a
//   coupled pair. Dynamic programme in O(min(n, m)) memory (one row over the shorter
//   sequence) and O(n m) time in the worst case. It runs restricted to cells whose value
//   stays below a threshold eps (cells above it cannot lie on a coupling better than eps);
//   eps starts just above a lower bound (the end points' distances) and doubles until a
//   coupling exists, never beyond the value of a known coupling (at most 11 passes). The
//   result is exact; close curves (the usual case) cost near n times the band width.
//
// 2-D variants: pass points with z = 0 (see flatten_xy).

#include <vector>

#include <Eigen/Core>

namespace yolotag::eval {

// Both throw EvalError when a sequence is empty.
double directed_hausdorff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);
double hausdorff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

double discrete_frechet(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);
// The plain Eiter–Mannila recurrence without the upper-bound pruning, same memory bound;
// the reference the pruned version is tested against.
double discrete_frechet_plain(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b);

// Copies with z set to 0, for the 2-D (x-y) metrics.
std::vector<Eigen::Vector3d> flatten_xy(const std::vector<Eigen::Vector3d>& points);

}  // namespace yolotag::eval
