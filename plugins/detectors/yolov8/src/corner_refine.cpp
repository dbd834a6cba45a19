#include "corner_refine.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace yolotag::yolov8 {

namespace {

// Bilinear sample, pixel centres at integers; false outside the image.
bool sample(const cv::Mat& g, double x, double y, double* v) {
  if (x < 0 || y < 0 || x > g.cols - 1.001 || y > g.rows - 1.001) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  const uchar* r0 = g.ptr<uchar>(y0);
  const uchar* r1 = g.ptr<uchar>(y0 + 1);
  *v = (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
  return true;
}

bool intersect(const cv::Vec4f& a, const cv::Vec4f& b, cv::Point2d* p) {
  // Lines as (vx, vy, x0, y0).
  const double det = a[0] * b[1] - a[1] * b[0];
  if (std::abs(det) < 1e-6) return false;
  const double dx = b[2] - a[2], dy = b[3] - a[3];
  const double t = (dx * b[1] - dy * b[0]) / det;
  *p = cv::Point2d(a[2] + t * a[0], a[3] + t * a[1]);
  return true;
}

// Signed distance of p from the line (vx, vy, x0, y0), (vx, vy) a unit vector.
double distance_to_line(const cv::Vec4f& l, const cv::Point2f& p) { return (p.x - l[2]) * l[1] - (p.y - l[3]) * l[0]; }

bool inside_image(const cv::Mat& g, const cv::Point2d& p) {
  return p.x >= -0.5 && p.y >= -0.5 && p.x <= g.cols - 0.5 && p.y <= g.rows - 0.5;
}

}  // namespace

bool refine_corners(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& o) {
  CV_Assert(grey.type() == CV_8UC1);
  const std::array<cv::Point2d, 4>& c = *corners;
  // The normal (-t.y, t.x) points inward for corners clockwise on screen; the other way for a
  // quad given counter-clockwise, which turns the polarity round.
  double area2 = 0;
  for (int k = 0; k < 4; ++k) area2 += c[k].x * c[(k + 1) % 4].y - c[(k + 1) % 4].x * c[k].y;
  const int polarity = area2 >= 0 ? o.inside_darker : -o.inside_darker;
  std::array<cv::Vec4f, 4> lines;
  double max_r = 0;
  for (int e = 0; e < 4; ++e) {
    const cv::Point2d a = c[e], b = c[(e + 1) % 4];
    const cv::Point2d d = b - a;
    const double len = std::hypot(d.x, d.y);
    if (len < 4) return false;
    const cv::Point2d t = d / len, n(-t.y, t.x);
    const double r = std::clamp(o.search_fraction * len, o.min_search_px, o.max_search_px);
    max_r = std::max(max_r, r);
    const double step = 0.5;
    const int ns = static_cast<int>(std::ceil(r / step));
    std::vector<cv::Point2f> pts;
    std::vector<double> at;           // per point, where along the edge (fraction of its length)
    int usable = 0;                   // samples whose profile (or, cut, enough of it) lies in the image
    bool all_whole = true;            // every sample's whole profile lies in the image
    for (int s = 0; s < o.samples_per_edge; ++s) {
      // Stay away from the corners, where the other edge disturbs the profile.
      const double f = 0.15 + 0.7 * (s + 0.5) / o.samples_per_edge;
      const cv::Point2d base = a + d * f;
      // The profile k = -ns-1 .. ns+1 steps along the normal, the guess at index c0. Near the
      // image's edge part of it may lie outside: a cut edge keeps the visible run around the
      // guess when it reaches 2 px either side.
      const int n_prof = 2 * ns + 3, c0 = ns + 1;
      std::vector<double> full(static_cast<std::size_t>(n_prof));
      std::vector<char> in(static_cast<std::size_t>(n_prof));
      for (int i = 0; i < n_prof; ++i)
        in[i] = sample(grey, base.x + n.x * (i - c0) * step, base.y + n.y * (i - c0) * step, &full[i]);
      if (!in[c0]) continue;
      int lo = c0, hi = c0;
      while (lo > 0 && in[lo - 1]) --lo;
      while (hi < n_prof - 1 && in[hi + 1]) ++hi;
      const bool whole = lo == 0 && hi == n_prof - 1;
      if (!whole && !(o.allow_cut && c0 - lo >= 4 && hi - c0 >= 4)) continue;
      all_whole = all_whole && whole;
      ++usable;
      const std::vector<double> prof(full.begin() + lo, full.begin() + hi + 1);
      // Strongest step of the asked polarity (positive: darker further in).
      int best = -1;
      double bestg = 0;
      std::vector<double> g(prof.size(), 0.0);
      for (std::size_t k = 1; k + 1 < prof.size(); ++k) {
        const double step_in = prof[k - 1] - prof[k + 1];
        g[k] = polarity == 0 ? std::abs(step_in) : std::max(0.0, polarity * step_in);
      }
      for (std::size_t k = 2; k + 2 < prof.size(); ++k)
        if (g[k] > bestg) bestg = g[k], best = static_cast<int>(k);
      if (best < 0 || bestg < 8.0) continue;  // no real edge here
      // The edge is where the profile crosses half-way between its dark and light levels next
      // to the gradient peak: unbiased for a symmetric blur, unlike the peak itself.
      const int lo_i = std::max(0, best - 6), hi_i = std::min(static_cast<int>(prof.size()) - 1, best + 6);
      double dark = prof[best], light = prof[best];
      for (int k = lo_i; k <= hi_i; ++k) dark = std::min(dark, prof[k]), light = std::max(light, prof[k]);
      const double mid = 0.5 * (dark + light);
      double pos = -1;
      for (int off = 0; off <= 6 && pos < 0; ++off)
        for (int k : {best - off, best + off - 1}) {
          if (k < 0 || k + 1 >= static_cast<int>(prof.size())) continue;
          const double a0 = prof[k] - mid, a1 = prof[k + 1] - mid;
          if ((a0 <= 0 && a1 > 0) || (a0 >= 0 && a1 < 0)) {
            pos = k + a0 / (a0 - a1);
            break;
          }
        }
      if (pos < 0) continue;
      const double dist = (pos + lo - c0) * step;
      const cv::Point2d p = base + n * dist;
      pts.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
      at.push_back(f);
    }
    const bool cut = o.allow_cut && !(all_whole && usable == o.samples_per_edge);
    const int min_points = cut ? std::max(4, (usable + 1) / 2) : std::max(4, o.samples_per_edge / 2);
    auto enough = [&] {
      if (static_cast<int>(pts.size()) < min_points) return false;
      // A cut edge's line is placed from the part that shows: too short a part, too loose a line.
      return !cut || *std::max_element(at.begin(), at.end()) - *std::min_element(at.begin(), at.end()) >=
                         o.min_visible_span;
    };
    if (!enough()) return false;
    cv::fitLine(pts, lines[e], cv::DIST_HUBER, 0, 0.01, 0.01);
    // Points on another step (a code cell's edge, where the square's edge lies beyond the search
    // or the image) sit a cell off the line and tilt even a Huber fit: drop them and fit again.
    std::vector<double> res(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) res[i] = std::abs(distance_to_line(lines[e], pts[i]));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double keep_within = std::max(1.0, 4.0 * sorted[sorted.size() / 2]);
    std::vector<cv::Point2f> kept;
    std::vector<double> kept_at;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (res[i] <= keep_within) kept.push_back(pts[i]), kept_at.push_back(at[i]);
    if (kept.size() < pts.size()) {
      pts.swap(kept);
      at.swap(kept_at);
      if (!enough()) return false;
      cv::fitLine(pts, lines[e], cv::DIST_HUBER, 0, 0.01, 0.01);
    }
  }
  std::array<cv::Point2d, 4> out;
  for (int k = 0; k < 4; ++k) {
    // Corner k lies on edge k-1 (from corner k-1 to k) and edge k (from k to k+1).
    if (!intersect(lines[(k + 3) % 4], lines[k], &out[k])) return false;
    const double reach = o.allow_cut && !inside_image(grey, out[k]) ? 2 * max_r : max_r;
    if (std::hypot(out[k].x - c[k].x, out[k].y - c[k].y) > reach) return false;
  }
  *corners = out;
  return true;
}

bool refine_corners_wide(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& options,
                         double coarse_fraction) {
  RefineOptions coarse = options;
  coarse.search_fraction = coarse_fraction;
  coarse.max_search_px = 1e9;  // the fraction alone bounds it
  std::array<cv::Point2d, 4> c = *corners;
  if (!refine_corners(grey, &c, coarse) || !refine_corners(grey, &c, options)) return false;
  *corners = c;
  return true;
}

}  // namespace yolotag::yolov8
