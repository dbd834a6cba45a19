#include "template_fit.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace yolotag::yolov8 {
namespace {

constexpr int kPadCells = 2;       // the tag image grown by its outer ring's colour, for the blur's reach
constexpr int kPixelsPerCell = 4;  // resolution of the blurred template
constexpr int kLighting = 7;       // offset plane (3), gain plane (3), level beyond the tag (1)

// The tag image (0..1) and the indicator of what lies beyond it (1 there), padded, upsampled and
// blurred: smooth functions of the place on the tag, so the model's pixels move smoothly with the
// corners. Beyond the tag image is whatever the marker is stuck on (a wider margin, a wall): the
// model gives it a level of its own, fitted like the gain and offset. The blur is an elliptic
// Gaussian (sigmas along and across direction theta, in cells): motion blur is a streak, and an
// isotropic Gaussian in its place pulls the corners by up to half a pixel at 7 px streaks. It is
// applied axis-aligned to a copy of the template turned by -theta.
class BlurredTemplate {
 public:
  BlurredTemplate(const cv::Mat& sharp, double sigma_along, double sigma_across, double theta) {
    const int n = sharp.cols;
    const int d = static_cast<int>(std::ceil(n * 1.4143)) + 2;
    c_ = (n - 1) / 2.0, c2_ = (d - 1) / 2.0;
    cos_ = std::cos(theta), sin_ = std::sin(theta);
    // template pixel P -> canvas Q = R(-theta) (P - c) + c2
    const cv::Matx23d M(cos_, sin_, c2_ - cos_ * c_ - sin_ * c_, -sin_, cos_, c2_ + sin_ * c_ - cos_ * c_);
    cv::Mat turned;
    cv::warpAffine(sharp, turned, M, cv::Size(d, d), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 1));
    const double sx = std::max(sigma_along * kPixelsPerCell, 0.3), sy = std::max(sigma_across * kPixelsPerCell, 0.3);
    cv::GaussianBlur(turned, image_, cv::Size(), sx, sy, cv::BORDER_REPLICATE);
  }
  // Values (tag, beyond) at cell coordinates (x, y) of the tag image (cell edges at integers).
  cv::Vec2f at(double x, double y) const {
    const double px = (x + kPadCells) * kPixelsPerCell - 0.5 - c_, py = (y + kPadCells) * kPixelsPerCell - 0.5 - c_;
    const double qx = cos_ * px + sin_ * py + c2_, qy = -sin_ * px + cos_ * py + c2_;
    if (!std::isfinite(qx) || !std::isfinite(qy)) return {0.f, 1.f};  // a degenerate quad's step
    const double cx = std::clamp(qx, 0.0, image_.cols - 1.001), cy = std::clamp(qy, 0.0, image_.rows - 1.001);
    const int x0 = static_cast<int>(cx), y0 = static_cast<int>(cy);
    const float fx = static_cast<float>(cx - x0), fy = static_cast<float>(cy - y0);
    const cv::Vec2f* r0 = image_.ptr<cv::Vec2f>(y0);
    const cv::Vec2f* r1 = image_.ptr<cv::Vec2f>(y0 + 1);
    return r0[x0] * ((1 - fx) * (1 - fy)) + r0[x0 + 1] * (fx * (1 - fy)) + r1[x0] * ((1 - fx) * fy) +
           r1[x0 + 1] * (fx * fy);
  }

 private:
  cv::Mat image_;  // CV_32FC2, the turned canvas, blurred
  double c_ = 0, c2_ = 0, cos_ = 1, sin_ = 0;
};

// A covariance's sigmas (along its major axis, across it) and the major axis' direction.
struct Ellipse {
  double along, across, theta;
};
Ellipse ellipse_of(double xx, double yy, double xy) {
  const double mean = (xx + yy) / 2, r = std::hypot((xx - yy) / 2, xy);
  return {std::sqrt(std::max(mean + r, 0.0)), std::sqrt(std::max(mean - r, 0.0)), 0.5 * std::atan2(2 * xy, xx - yy)};
}

// The covariance kept positive definite (a step of the fit may leave it) and under 3 cells of
// sigma (beyond, the code is gone; and the blur's kernel grows with it).
void keep_positive(double* xx, double* yy, double* xy) {
  if (!std::isfinite(*xx) || !std::isfinite(*yy) || !std::isfinite(*xy)) *xx = *yy = 1e-4, *xy = 0;
  *xx = std::clamp(*xx, 1e-4, 9.0), *yy = std::clamp(*yy, 1e-4, 9.0);
  const double lim = 0.99 * std::sqrt(*xx * *yy);
  *xy = std::clamp(*xy, -lim, lim);
}

cv::Point2d apply(const cv::Matx33d& H, double x, double y) {
  const double w = H(2, 0) * x + H(2, 1) * y + H(2, 2);
  return {(H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w, (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w};
}

struct Params {
  static constexpr int kCount = 11;
  // corners x0 y0 .. x3 y3, then the blur's covariance in cells^2: xx, yy, xy (smooth also where
  // the blur is round, which sigmas and a direction are not)
  std::array<double, kCount> v{};
  std::array<cv::Point2d, 4> corners() const {
    return {cv::Point2d(v[0], v[1]), cv::Point2d(v[2], v[3]), cv::Point2d(v[4], v[5]), cv::Point2d(v[6], v[7])};
  }
};

class Problem {
 public:
  Problem(const cv::Mat& grey, const yolotag::apriltag::TagImage& tag, double edge_cells)
      : grey_(grey), tag_(tag), edge_(edge_cells) {
    cv::Mat cells, beyond(tag.cells.size(), CV_32F, cv::Scalar(0));
    tag.cells.convertTo(cells, CV_32F, 1.0 / 255.0);
    cv::copyMakeBorder(cells, cells, kPadCells, kPadCells, kPadCells, kPadCells, cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::copyMakeBorder(beyond, beyond, kPadCells, kPadCells, kPadCells, kPadCells, cv::BORDER_CONSTANT, cv::Scalar(1));
    cv::Mat both;
    cv::merge(std::vector<cv::Mat>{cells, beyond}, both);
    cv::resize(both, sharp_, cv::Size(), kPixelsPerCell, kPixelsPerCell, cv::INTER_NEAREST);
  }

  // The frame pixels fitted with corners p: those whose place on the tag lies inside the tag
  // image less edge_ cells. False when they are too few or all alike.
  bool select_pixels(const Params& p) {
    const cv::Matx33d H = yolotag::apriltag::cells_to_image(tag_.border_start, tag_.width_at_border, p.corners());
    const cv::Matx33d Hinv = H.inv();
    const double tw = tag_.total_width;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (const auto& [cx, cy] : {std::pair{0.0, 0.0}, {tw, 0.0}, {tw, tw}, {0.0, tw}}) {
      const cv::Point2d q = apply(H, cx, cy);
      x0 = std::min(x0, q.x), y0 = std::min(y0, q.y), x1 = std::max(x1, q.x), y1 = std::max(y1, q.y);
    }
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return false;
    if (x1 < 0 || y1 < 0 || x0 > grey_.cols - 1 || y0 > grey_.rows - 1) return false;
    // A marker partly outside the frame is fitted on its pixels inside; a large one on every
    // stride-th pixel (about 3 per cell across), which costs the fit nothing of its accuracy.
    const int stride = static_cast<int>(std::clamp(std::sqrt((x1 - x0) * (y1 - y0)) / tw / 3, 1.0, 64.0));
    const int xa = static_cast<int>(std::max(0.0, std::floor(x0))), ya = static_cast<int>(std::max(0.0, std::floor(y0)));
    const int xb = static_cast<int>(std::min(grey_.cols - 1.0, std::ceil(x1)));
    const int yb = static_cast<int>(std::min(grey_.rows - 1.0, std::ceil(y1)));
    pixels_.clear();
    values_.clear();
    for (int y = ya; y <= yb; y += stride)
      for (int x = xa; x <= xb; x += stride) {
        const cv::Point2d u = apply(Hinv, x, y);
        if (u.x < edge_ || u.y < edge_ || u.x > tw - edge_ || u.y > tw - edge_) continue;
        pixels_.emplace_back(x, y);
        values_.push_back(grey_.at<std::uint8_t>(y, x));
      }
    if (pixels_.size() < 64) return false;
    double mean = 0, var = 0;
    for (double v : values_) mean += v;
    mean /= static_cast<double>(values_.size());
    for (double v : values_) var += (v - mean) * (v - mean);
    variance_ = var / static_cast<double>(values_.size());
    return variance_ > 1.0;
  }

  // Residuals (frame - model) at the selected pixels, the model's lighting solved by least
  // squares: offset and gain each a plane over the tag (a lighting gradient, glare across a
  // large marker), plus the level of what lies beyond the tag image; their sum of squares.
  using Lighting = cv::Vec<double, kLighting>;
  using LightingNormal = cv::Matx<double, kLighting, kLighting>;
  // The lighting's least-squares problem at some corners and blur: its basis at every pixel,
  // normal matrix and solution.
  struct LightingFit {
    std::vector<Lighting> basis;
    LightingNormal normal;
    Lighting coef;
  };

  // Residuals with the lighting solved for these corners and blur (to *fit when given).
  double residuals(const Params& p, std::vector<double>* r, LightingFit* fit = nullptr) const {
    const BlurredTemplate& t = blurred(p);
    const cv::Matx33d Hinv = yolotag::apriltag::cells_to_image(tag_.border_start, tag_.width_at_border, p.corners()).inv();
    const double tw = tag_.total_width;
    std::vector<Lighting> basis(pixels_.size());
    LightingNormal AtA = LightingNormal::zeros();
    Lighting Atb = Lighting::all(0.0);
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
      const cv::Point2d u = apply(Hinv, pixels_[i].x, pixels_[i].y);
      const cv::Vec2f m = t.at(u.x, u.y);
      const double x = u.x / tw - 0.5, y = u.y / tw - 0.5;
      basis[i] = Lighting(1.0, x, y, m[0], m[0] * x, m[0] * y, m[1]);
      // The upper triangle only; mirrored below.
      for (int a = 0; a < kLighting; ++a)
        for (int b = a; b < kLighting; ++b) AtA(a, b) += basis[i][a] * basis[i][b];
      Atb += basis[i] * values_[i];
    }
    for (int a = 0; a < kLighting; ++a)
      for (int b = 0; b < a; ++b) AtA(a, b) = AtA(b, a);
    Lighting solved;
    cv::solve(AtA, Atb, solved, cv::DECOMP_SVD);
    r->resize(pixels_.size());
    double cost = 0;
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
      (*r)[i] = values_[i] - basis[i].dot(solved);
      cost += (*r)[i] * (*r)[i];
    }
    if (fit) fit->basis = std::move(basis), fit->normal = AtA, fit->coef = solved;
    return cost;
  }

  // Residuals with the lighting held at `coef`: the Jacobian's columns by these need no
  // least-squares solve each; the fit then projects the lighting's own change out of them
  // (variable projection's Kaufman step).
  void residuals_at(const Params& p, const Lighting& coef, std::vector<double>* r) const {
    const BlurredTemplate& t = blurred(p);
    const cv::Matx33d Hinv = yolotag::apriltag::cells_to_image(tag_.border_start, tag_.width_at_border, p.corners()).inv();
    const double tw = tag_.total_width;
    r->resize(pixels_.size());
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
      const cv::Point2d u = apply(Hinv, pixels_[i].x, pixels_[i].y);
      const cv::Vec2f m = t.at(u.x, u.y);
      const double x = u.x / tw - 0.5, y = u.y / tw - 0.5;
      const double model = coef[0] + coef[1] * x + coef[2] * y + m[0] * (coef[3] + coef[4] * x + coef[5] * y) + m[1] * coef[6];
      (*r)[i] = values_[i] - model;
    }
  }

  // The Jacobian's columns 8-10 (the blur's covariance xx, yy, xy in cells^2) with the lighting
  // held at `coef`, in closed form: a Gaussian blur obeys the heat equation, so its change with
  // the covariance is half the blurred image's second derivative (d/dxx = 1/2 d2/dx2, d/dyy =
  // 1/2 d2/dy2, d/dxy = d2/dxdy: xy stands for both off-diagonal entries). Second differences
  // of the blurred template, one of its pixels apart, in place of three re-blurred templates.
  void blur_columns(const Params& p, const Lighting& coef, cv::Mat* J) const {
    const BlurredTemplate& t = blurred(p);
    const cv::Matx33d Hinv = yolotag::apriltag::cells_to_image(tag_.border_start, tag_.width_at_border, p.corners()).inv();
    const double tw = tag_.total_width, h = 1.0 / kPixelsPerCell;
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
      const cv::Point2d u = apply(Hinv, pixels_[i].x, pixels_[i].y);
      const double x = u.x / tw - 0.5, y = u.y / tw - 0.5;
      const cv::Vec2f c = t.at(u.x, u.y);
      const cv::Vec2f dxx = (t.at(u.x + h, u.y) + t.at(u.x - h, u.y) - 2.0f * c) / static_cast<float>(h * h);
      const cv::Vec2f dyy = (t.at(u.x, u.y + h) + t.at(u.x, u.y - h) - 2.0f * c) / static_cast<float>(h * h);
      const cv::Vec2f dxy = (t.at(u.x + h, u.y + h) - t.at(u.x + h, u.y - h) - t.at(u.x - h, u.y + h) +
                             t.at(u.x - h, u.y - h)) / static_cast<float>(4 * h * h);
      const double gain = coef[3] + coef[4] * x + coef[5] * y, beyond = coef[6];
      // Residual = frame - model: its derivative is minus the model's.
      const int row = static_cast<int>(i);
      J->at<double>(row, 8) = -0.5 * (dxx[0] * gain + dxx[1] * beyond);
      J->at<double>(row, 9) = -0.5 * (dyy[0] * gain + dyy[1] * beyond);
      J->at<double>(row, 10) = -(dxy[0] * gain + dxy[1] * beyond);
    }
  }

  double variance() const { return variance_; }

 private:
  // The corners' derivatives share one blur: it depends on the blur's parameters only.
  const BlurredTemplate& blurred(const Params& p) const {
    const std::array<double, 3> blur = {p.v[8], p.v[9], p.v[10]};
    if (!cached_ || cached_blur_ != blur) {
      const Ellipse e = ellipse_of(blur[0], blur[1], blur[2]);
      cached_.emplace(sharp_, e.along, e.across, e.theta);
      cached_blur_ = blur;
    }
    return *cached_;
  }

 public:
  std::size_t size() const { return pixels_.size(); }

 private:
  const cv::Mat& grey_;
  const yolotag::apriltag::TagImage& tag_;
  double edge_;
  cv::Mat sharp_;
  std::vector<cv::Point> pixels_;
  std::vector<double> values_;
  double variance_ = 0;
  mutable std::optional<BlurredTemplate> cached_;
  mutable std::array<double, 3> cached_blur_{};
};

double side_of(const std::array<cv::Point2d, 4>& c) {
  double s = 0;
  for (int i = 0; i < 4; ++i) s += cv::norm(c[static_cast<std::size_t>((i + 1) % 4)] - c[static_cast<std::size_t>(i)]);
  return s / 4;
}

}  // namespace

TemplateFit fit_tag_template(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                             const yolotag::apriltag::TagImage& tag, const TemplateFitOptions& o) {
  CV_Assert(grey.type() == CV_8UC1);
  TemplateFit out;
  out.corners = corners;
  const double side = side_of(corners);
  if (!(side > 2.0)) return out;
  const double cell_px = side / tag.width_at_border;
  Params p;
  for (int i = 0; i < 4; ++i) p.v[2 * i] = corners[i].x, p.v[2 * i + 1] = corners[i].y;
  const double s0 = o.initial_sigma_px / cell_px;
  p.v[8] = p.v[9] = s0 * s0;
  p.v[10] = 0.0;
  Problem prob(grey, tag, o.edge_cells);
  if (!prob.select_pixels(p)) return out;

  std::vector<double> r, r2;
  Problem::LightingFit light, light2;
  double cost = prob.residuals(p, &r, &light);
  double lambda = 1e-3;
  const std::array<double, Params::kCount> step = {0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.005, 0.005, 0.005};
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    // Jacobian by forward differences; the fitted pixels stay those of this iteration's start.
    const std::size_t n = r.size();
    cv::Mat J(static_cast<int>(n), Params::kCount, CV_64F);
    for (int k = 0; k < 8; ++k) {
      Params q = p;
      q.v[static_cast<std::size_t>(k)] += step[static_cast<std::size_t>(k)];
      prob.residuals_at(q, light.coef, &r2);
      for (std::size_t i = 0; i < n; ++i)
        J.at<double>(static_cast<int>(i), k) = (r2[i] - r[i]) / step[static_cast<std::size_t>(k)];
    }
    prob.blur_columns(p, light.coef, &J);
    // With the lighting held, the columns also carry what a change of lighting would explain:
    // projected onto the complement of the lighting's basis (J - B (B'B)^-1 B'J), they give
    // the step of the corners and blur with the lighting solved at every point.
    const cv::Mat B(static_cast<int>(n), kLighting, CV_64F, light.basis.data());
    cv::Mat BtJ = B.t() * J, proj;
    cv::solve(cv::Mat(light.normal), BtJ, proj, cv::DECOMP_SVD);
    J -= B * proj;
    const cv::Mat rv(static_cast<int>(n), 1, CV_64F, r.data());
    const cv::Mat JtJ = J.t() * J, Jtr = J.t() * rv;
    bool improved = false;
    double moved = 0;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      cv::Mat A = JtJ.clone();
      // Damped, with a floor for a parameter the pixels say nothing about.
      const double floor = 1e-9 * cv::trace(JtJ)[0];
      for (int k = 0; k < Params::kCount; ++k) A.at<double>(k, k) = A.at<double>(k, k) * (1.0 + lambda) + floor;
      cv::Mat delta;
      if (!cv::solve(A, -Jtr, delta, cv::DECOMP_CHOLESKY)) {
        lambda *= 10;
        continue;
      }
      Params q = p;
      for (int k = 0; k < Params::kCount; ++k) q.v[static_cast<std::size_t>(k)] += delta.at<double>(k);
      keep_positive(&q.v[8], &q.v[9], &q.v[10]);
      const double c = prob.residuals(q, &r2, &light2);
      if (c < cost) {
        moved = 0;
        for (int k = 0; k < 8; ++k) moved = std::max(moved, std::abs(delta.at<double>(k)));
        p = q, cost = c, r = r2, improved = true;
        std::swap(light, light2);
        lambda = std::max(lambda / 3, 1e-7);
      } else {
        lambda *= 4;
      }
    }
    if (!improved || moved < 0.005) break;  // px
  }
  out.iterations = it + 1;
  const std::array<cv::Point2d, 4> fitted = p.corners();
  const double px_per_cell = side_of(fitted) / tag.width_at_border;
  const Ellipse blur = ellipse_of(p.v[8], p.v[9], p.v[10]);
  out.sigma_px = blur.along * px_per_cell;
  out.sigma_minor_px = blur.across * px_per_cell;
  out.sigma_cells = blur.along;
  out.explained = 1.0 - cost / static_cast<double>(r.size()) / prob.variance();
  double move = 0;
  for (int i = 0; i < 4; ++i) move = std::max(move, cv::norm(fitted[static_cast<std::size_t>(i)] - corners[static_cast<std::size_t>(i)]));
  out.ok = move <= o.max_move_fraction * side && out.sigma_px <= o.max_sigma_px &&
           out.explained >= o.min_explained;
  if (out.ok) out.corners = fitted;
  return out;
}

}  // namespace yolotag::yolov8
