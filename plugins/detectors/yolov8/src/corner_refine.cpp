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

}  // namespace

bool refine_corners(const cv::Mat& grey, std::array<cv::Point2d, 4>* corners, const RefineOptions& o) {
  CV_Assert(grey.type() == CV_8UC1);
  const std::array<cv::Point2d, 4>& c = *corners;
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
    for (int s = 0; s < o.samples_per_edge; ++s) {
      // Stay away from the corners, where the other edge disturbs the profile.
      const double f = 0.15 + 0.7 * (s + 0.5) / o.samples_per_edge;
      const cv::Point2d base = a + d * f;
      std::vector<double> prof;
      bool ok = true;
      for (int k = -ns - 1; k <= ns + 1 && ok; ++k) {
        double v;
        ok = sample(grey, base.x + n.x * k * step, base.y + n.y * k * step, &v);
        prof.push_back(v);
      }
      if (!ok) continue;
      // Strongest step (either polarity is fine: we only need where the edge is).
      int best = -1;
      double bestg = 0;
      std::vector<double> g(prof.size(), 0.0);
      for (std::size_t k = 1; k + 1 < prof.size(); ++k) g[k] = std::abs(prof[k + 1] - prof[k - 1]);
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
      const double dist = (pos - (ns + 1)) * step;
      const cv::Point2d p = base + n * dist;
      pts.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
    }
    if (static_cast<int>(pts.size()) < std::max(4, o.samples_per_edge / 2)) return false;
    cv::fitLine(pts, lines[e], cv::DIST_HUBER, 0, 0.01, 0.01);
  }
  std::array<cv::Point2d, 4> out;
  for (int k = 0; k < 4; ++k) {
    // Corner k lies on edge k-1 (from corner k-1 to k) and edge k (from k to k+1).
    if (!intersect(lines[(k + 3) % 4], lines[k], &out[k])) return false;
    if (std::hypot(out[k].x - c[k].x, out[k].y - c[k].y) > max_r) return false;
  }
  *corners = out;
  return true;
}

}  // namespace yolotag::yolov8
