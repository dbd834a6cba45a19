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

// Values of two valid couplings, each an upper bound of the optimum: the proportional one
// (row i with column round(i (m-1)/(n-1)), good for curves sampled alike) and the one that
// always steps to the cheapest successor (good for curves that drift in time).
double upper_bound(const Points& a, const Points& b) {
  const std::size_t n = a.size(), m = b.size();  // n >= m
  double prop = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = n == 1 ? 0 : static_cast<std::size_t>(std::llround(static_cast<double>(i) * static_cast<double>(m - 1) / static_cast<double>(n - 1)));
    prop = std::max(prop, d2(a, b, i, j));
  }
  std::size_t i = 0, j = 0;
  double greedy = d2(a, b, 0, 0);
  while ((i + 1 < n || j + 1 < m) && greedy < prop) {
    double best = kInf;
    std::size_t bi = i, bj = j;
    if (i + 1 < n && j + 1 < m) { best = d2(a, b, i + 1, j + 1); bi = i + 1; bj = j + 1; }
    if (i + 1 < n) { const double v = d2(a, b, i + 1, j); if (v < best) { best = v; bi = i + 1; bj = j; } }
    if (j + 1 < m) { const double v = d2(a, b, i, j + 1); if (v < best) { best = v; bi = i; bj = j + 1; } }
    i = bi;
    j = bj;
    greedy = std::max(greedy, best);
  }
  // A greedy walk stopped early (already worse than `prop`) is no coupling: use `prop`.
  return (i + 1 == n && j + 1 == m) ? std::min(prop, greedy) : prop;
}

// The recurrence restricted to cells whose value is <= eps2: every other cell is infinite.
// Returns the end cell's value, or infinity when no coupling stays within eps2. When one
// does, the result is the exact optimum: any coupling through an excluded cell is worse
// than eps2 and so worse than the one found. Row i keeps its finite cells in [lo, hi].
double banded(const Points& a, const Points& b, double eps2, std::vector<double>& row) {
  const std::size_t n = a.size(), m = b.size();
  std::fill(row.begin(), row.end(), kInf);
  std::size_t lo = 0, hi = 0;
  row[0] = d2(a, b, 0, 0);
  if (row[0] > eps2) return kInf;
  for (std::size_t j = 1; j < m; ++j) {
    const double v = std::max(row[j - 1], d2(a, b, 0, j));
    if (v > eps2) break;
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
        if (d <= eps2) v = std::max(best, d);
      }
      diag = up;
      row[j] = v;
      left = v;
      if (v != kInf) {
        new_lo = std::min(new_lo, j);
        new_hi = j;
      }
    }
    if (new_lo == m) return kInf;  // the band died: no coupling within eps2
    lo = new_lo;
    hi = new_hi;
  }
  return hi == m - 1 ? row[m - 1] : kInf;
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
  const Points& a = swap ? b_in : a_in;  // rows: the longer sequence
  const Points& b = swap ? a_in : b_in;  // columns: the shorter one (the row buffer)
  const std::size_t n = a.size(), m = b.size();
  // The optimum lies in [lower, upper]: the end points must be coupled, and any coupling's
  // value bounds it from above. Try thresholds from just above the lower bound, doubling
  // the distance each time; the last try (at `upper`) always succeeds, and at most 11 tries
  // are made (the first at upper/1024 or above), so the worst case stays O(n m).
  const double upper = upper_bound(a, b);
  const double lower = std::max(d2(a, b, 0, 0), d2(a, b, n - 1, m - 1));
  std::vector<double> row(m);
  double eps2 = std::max(lower * 1.5625, upper / (1024.0 * 1024.0));  // (1.25 d)^2, (upper/1024)^2
  while (true) {
    if (eps2 >= upper) eps2 = upper;
    const double v = banded(a, b, eps2, row);
    if (v != kInf) return std::sqrt(v);
    if (eps2 == upper)  // impossible: the bound is the value of a coupling
      throw std::logic_error("discrete_frechet: no coupling within the upper bound " + std::to_string(std::sqrt(upper)));
    eps2 *= 4.0;  // twice the distance
  }
}

}  // namespace yolotag::eval
