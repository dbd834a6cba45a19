// Discrete Fréchet distance (Eiter & Mannila 1994) in O(min(n, m)) memory.
//
// The recurrence, on squared distances (max and min commute with the square root):
//   c(i, j) = max(d(i, j), min(c(i-1, j), c(i-1, j-1), c(i, j-1)))
// kept as one row over the shorter sequence.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "yolotag_eval/curve_distance.hpp"
#include "yolotag_eval/errors.hpp"

namespace yolotag::eval {

namespace {

using Points = std::vector<Eigen::Vector3d>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// One definition of the cell cost, so the bound and the programme compare equal values.
inline double d2(const Points& a, const Points& b, std::size_t i, std::size_t j) {
  return (a[i] - b[j]).squaredNorm();
}

void check(const Points& a, const Points& b) {
  if (a.empty() || b.empty()) throw EvalError("Fréchet distance of an empty point sequence");
}

// Value of the coupling that always steps to the cheapest of the three successors: a valid
// coupling, so its value bounds the optimum from above.
double greedy_bound(const Points& a, const Points& b) {
  std::size_t i = 0, j = 0;
  const std::size_t n = a.size(), m = b.size();
  double worst = d2(a, b, 0, 0);
  while (i + 1 < n || j + 1 < m) {
    double best = kInf;
    std::size_t bi = i, bj = j;
    if (i + 1 < n && j + 1 < m) { best = d2(a, b, i + 1, j + 1); bi = i + 1; bj = j + 1; }
    if (i + 1 < n) { const double v = d2(a, b, i + 1, j); if (v < best) { best = v; bi = i + 1; bj = j; } }
    if (j + 1 < m) { const double v = d2(a, b, i, j + 1); if (v < best) { best = v; bi = i; bj = j + 1; } }
    i = bi;
    j = bj;
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

double discrete_frechet_plain(const Points& a_in, const Points& b_in) {
  check(a_in, b_in);
  const bool swap = a_in.size() < b_in.size();
  const Points& a = swap ? b_in : a_in;  // rows: the longer sequence
  const Points& b = swap ? a_in : b_in;  // columns: the shorter one (the row buffer)
  const std::size_t n = a.size(), m = b.size();
  std::vector<double> row(m);
  row[0] = d2(a, b, 0, 0);
  for (std::size_t j = 1; j < m; ++j) row[j] = std::max(row[j - 1], d2(a, b, 0, j));
  for (std::size_t i = 1; i < n; ++i) {
    double diag = row[0];
    row[0] = std::max(row[0], d2(a, b, i, 0));
    for (std::size_t j = 1; j < m; ++j) {
      const double up = row[j];
      row[j] = std::max(std::min({up, diag, row[j - 1]}), d2(a, b, i, j));
      diag = up;
    }
  }
  return std::sqrt(row[m - 1]);
}

double discrete_frechet(const Points& a_in, const Points& b_in) {
  check(a_in, b_in);
  const bool swap = a_in.size() < b_in.size();
  const Points& a = swap ? b_in : a_in;
  const Points& b = swap ? a_in : b_in;
  const std::size_t n = a.size(), m = b.size();
  const double ub = greedy_bound(a, b);

  // Cells with a value above `ub` are infinite: no optimal coupling passes through them.
  // Row i keeps the finite cells inside [lo, hi]; everything outside is infinite.
  std::vector<double> row(m, kInf);
  std::size_t lo = 0, hi = 0;
  row[0] = d2(a, b, 0, 0);
  for (std::size_t j = 1; j < m; ++j) {
    const double v = std::max(row[j - 1], d2(a, b, 0, j));
    if (v > ub) break;
    row[j] = v;
    hi = j;
  }
  for (std::size_t i = 1; i < n; ++i) {
    std::size_t new_lo = m, new_hi = 0;
    double diag = kInf, left = kInf;  // c(i-1, lo-1) and c(i, lo-1): outside the band
    for (std::size_t j = lo; j < m; ++j) {
      const double up = j <= hi ? row[j] : kInf;
      const double best = std::min({up, diag, left});
      if (best == kInf && j > hi) break;  // nothing to the right can be reached
      double v = kInf;
      if (best != kInf) {
        const double d = d2(a, b, i, j);
        if (d <= ub) v = std::max(best, d);
      }
      diag = up;
      row[j] = v;
      left = v;
      if (v != kInf) {
        new_lo = std::min(new_lo, j);
        new_hi = j;
      }
    }
    if (new_lo == m)  // impossible: the greedy coupling itself stays within the bound
      throw std::logic_error("discrete_frechet: band became empty (bound " + std::to_string(ub) + ")");
    lo = new_lo;
    hi = new_hi;
  }
  if (hi != m - 1) throw std::logic_error("discrete_frechet: end cell outside the band");
  return std::sqrt(row[m - 1]);
}

}  // namespace yolotag::eval
