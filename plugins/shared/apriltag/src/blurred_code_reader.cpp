#include "yolotag/apriltag/blurred_code_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::apriltag {
namespace {

// The blur's widths tried, in pixels at the working resolution (a marker kTargetSidePx across:
// 0.15, 0.35 and 0.7 of a tag36h11 cell's 4 px).
constexpr double kSigmasPx[] = {0.6, 1.4, 2.8};
constexpr int kSuper = 4;         // sub-pixel samples per axis for each pixel's cover of the cells
constexpr int kMinPixels = 30;
constexpr double kMaxWorkingPixels = 256.0 * 256.0;
constexpr int kFixed = 0, kBeyond = 1, kFirstBit = 2;  // model channels

cv::Point2d apply(const cv::Matx33d& H, double x, double y) {
  const double w = H(2, 0) * x + H(2, 1) * y + H(2, 2);
  return {(H(0, 0) * x + H(0, 1) * y + H(0, 2)) / w, (H(1, 0) * x + H(1, 1) * y + H(1, 2)) / w};
}

}  // namespace

BlurredCodeReader::~BlurredCodeReader() = default;
BlurredCodeReader::BlurredCodeReader(BlurredCodeReader&&) noexcept = default;
BlurredCodeReader& BlurredCodeReader::operator=(BlurredCodeReader&&) noexcept = default;

BlurredCodeReader::BlurredCodeReader(const std::string& family, const std::vector<std::string>& rivals)
    : layout_(family, 0) {
  for (const std::string& r : rivals)
    if (r != family) rivals_.emplace_back(r);
  const TagImage tag = family_tag_image(family, 0);
  const int n = tag.total_width;
  total_width_ = n;
  const std::vector<cv::Point2i>& cells = layout_.bit_cells();
  const int nbits = static_cast<int>(cells.size());
  if (nbits > 64) throw std::invalid_argument("family " + family + " has too many bits for the blurred read");
  bit_at_.assign(static_cast<std::size_t>(n * n), -1);
  for (int i = 0; i < nbits; ++i) bit_at_[static_cast<std::size_t>(cells[static_cast<std::size_t>(i)].y * n + cells[static_cast<std::size_t>(i)].x)] = i;
  fixed_.assign(static_cast<std::size_t>(n * n), 0.f);
  beyond_.assign(static_cast<std::size_t>(n * n), 0);
  const int bs = layout_.border_start(), wb = layout_.width_at_border();
  int lo = bs, hi = bs + wb;  // the extent of the border square and the bits, in cells
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * n + x);
      if (bit_at_[i] >= 0) {
        lo = std::min({lo, x, y});
        hi = std::max({hi, x + 1, y + 1});
      } else if (x == 0 || y == 0 || x == n - 1 || y == n - 1) {
        beyond_[i] = 1;  // the printed margin's width varies; beyond it lies anything
      } else {
        fixed_[i] = tag.cells.at<std::uint8_t>(y, x) > 0 ? 1.f : 0.f;
      }
    }
  fit_lo_ = lo - 0.5;
  fit_hi_ = hi + 0.5;
  // Row 4 c + k: which sampled bits are white when the marker shows code c turned k times.
  const std::vector<std::uint64_t>& codes = layout_.codes();
  words_.reserve(codes.size() * 4);
  for (const std::uint64_t code : codes)
    for (int k = 0; k < 4; ++k) {
      const std::vector<int>& perm = layout_.permutation(k);
      std::uint64_t w = 0;
      for (int i = 0; i < nbits; ++i)
        if ((code >> (nbits - 1 - i)) & 1u) w |= std::uint64_t{1} << perm[static_cast<std::size_t>(i)];
      words_.push_back(w);
    }
}

BlurredReading BlurredCodeReader::read(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                       const BlurredLimits& limits, BlurredGuards guards) const {
  if (!(limits.min_log_ratio >= 0) || !(limits.min_explained >= 0))
    throw std::invalid_argument("blurred read limits must be >= 0 (min_log_ratio " + std::to_string(limits.min_log_ratio) +
                                ", min_explained " + std::to_string(limits.min_explained) + ")");
  BlurredReading r = fit(grey, corners);
  if (r.refusal == BlurredRefusal::kNoFit) return r;
  if (!(r.log_ratio >= limits.min_log_ratio && r.explained >= limits.min_explained)) {
    r.refusal = BlurredRefusal::kLimits;
    return r;
  }
  r.refusal = guard(grey, corners, r, guards);
  r.ok = r.refusal == BlurredRefusal::kNone;
  return r;
}

BlurredRefusal BlurredCodeReader::guard(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                        const BlurredReading& r, BlurredGuards guards) const {
  const int wb = layout_.width_at_border();
  const cv::Point2d along = (corners[1] - corners[0]) / wb, down = (corners[3] - corners[0]) / wb;
  if (guards == BlurredGuards::kShiftedAndRivals)
    for (const cv::Point2d step : {along, -along, down, -down}) {
      std::array<cv::Point2d, 4> moved = corners;
      for (cv::Point2d& p : moved) p += step;
      if (fit_at(grey, moved, r.sigma_px).explained > r.explained) return BlurredRefusal::kShiftedFitsBetter;
    }
  for (const BlurredCodeReader& rival : rivals_)
    if (rival.fit_at(grey, corners, r.sigma_px).explained > r.explained) return BlurredRefusal::kRivalFitsBetter;
  return BlurredRefusal::kNone;
}

BlurredReading BlurredCodeReader::fit(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const {
  return fit_blurs(grey, corners, -1.0);
}

BlurredReading BlurredCodeReader::guess(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const {
  return fit_blurs(grey, corners, 0.0);
}

BlurredReading BlurredCodeReader::fit_at(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                         double sigma_px) const {
  if (!(sigma_px > 0) || !std::isfinite(sigma_px))
    throw std::invalid_argument("blurred read: sigma_px must be > 0, not " + std::to_string(sigma_px));
  return fit_blurs(grey, corners, sigma_px);
}

BlurredReading BlurredCodeReader::fit_blurs(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                            double sigma_px) const {
  CV_Assert(grey.type() == CV_8UC1);
  BlurredReading out;
  const int n = total_width_, nbits = static_cast<int>(layout_.bit_cells().size());
  double area = 0.0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d& a = corners[static_cast<std::size_t>(i)];
    const cv::Point2d& b = corners[static_cast<std::size_t>((i + 1) % 4)];
    area += a.x * b.y - b.x * a.y;
  }
  const double side = std::sqrt(std::abs(area) / 2);
  if (!(side >= 2.0) || !std::isfinite(side)) return out;
  const cv::Matx33d H = cells_to_image(layout_.border_start(), layout_.width_at_border(), corners);
  const cv::Matx33d Hi = H.inv();
  const double s = std::min(1.0, kTargetSidePx / side);  // working pixels per frame pixel
  // The tag image's extent in the frame, grown by the widest blur's reach.
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const cv::Point2d c : {cv::Point2d(0, 0), cv::Point2d(n, 0), cv::Point2d(n, n), cv::Point2d(0, n)}) {
    const cv::Point2d p = apply(H, c.x, c.y);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return out;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // The blurs tried, at the working resolution: the three widths, or the one given.
  std::vector<double> sigmas(std::begin(kSigmasPx), std::end(kSigmasPx));
  if (sigma_px > 0) sigmas = {std::max(sigma_px * s, 0.3)};
  if (sigma_px == 0) sigmas = {kSigmasPx[1]};
  const double pad = (3 * *std::max_element(sigmas.begin(), sigmas.end()) + 3) / s;
  // A marker 32 px across needs ~64 x 64 working pixels; far more means a quad whose homography
  // throws the tag image's corners wide (a near-degenerate one): no marker, and no memory spent.
  if ((x1 - x0 + 2 * pad) * s * (y1 - y0 + 2 * pad) * s > kMaxWorkingPixels) return out;
  const cv::Rect R(static_cast<int>(std::floor(x0 - pad)), static_cast<int>(std::floor(y0 - pad)),
                   static_cast<int>(std::ceil(x1 - x0 + 2 * pad)) + 1, static_cast<int>(std::ceil(y1 - y0 + 2 * pad)) + 1);
  const int W = std::max(1, static_cast<int>(std::lround(R.width * s)));
  const int Hh = std::max(1, static_cast<int>(std::lround(R.height * s)));
  const cv::Rect I = R & cv::Rect(0, 0, grey.cols, grey.rows);
  if (I.empty()) return out;
  cv::Mat crop, inside = cv::Mat::zeros(R.size(), CV_32F);
  cv::copyMakeBorder(grey(I), crop, I.y - R.y, R.br().y - I.br().y, I.x - R.x, R.br().x - I.br().x, cv::BORDER_REPLICATE);
  inside(cv::Rect(I.x - R.x, I.y - R.y, I.width, I.height)).setTo(1.f);
  crop.convertTo(crop, CV_32F);
  cv::Mat obs = crop, valid = inside;
  if (W != R.width || Hh != R.height) {
    cv::resize(crop, obs, cv::Size(W, Hh), 0, 0, cv::INTER_AREA);
    cv::resize(inside, valid, cv::Size(W, Hh), 0, 0, cv::INTER_AREA);
  }
  const double fx = static_cast<double>(R.width) / W, fy = static_cast<double>(R.height) / Hh;  // frame px per working px

  // Each working pixel's cover of the tag image's cells: the fixed cells' colour, what lies
  // beyond the tag image, and each bit's cell. The fit uses the pixels over the bits and border.
  const int C = kFirstBit + nbits;
  cv::Mat model(Hh, W, CV_32FC(C), cv::Scalar::all(0));
  std::vector<int> fitted;  // pixel indices
  const float w1 = 1.f / (kSuper * kSuper);
  // The family-image cell (row-major index) a point in cell coordinates lies in; -1 beyond it.
  auto cell_at = [&](const cv::Point2d& u) {
    const double cu = std::floor(u.x), cv_ = std::floor(u.y);
    if (!(cu >= 0 && cu < n && cv_ >= 0 && cv_ < n)) return -1;
    return static_cast<int>(cv_) * n + static_cast<int>(cu);
  };
  auto add_cover = [&](float* px, int cell, float w) {
    if (cell < 0) {
      px[kBeyond] += w;
      return;
    }
    const std::size_t i = static_cast<std::size_t>(cell);
    if (bit_at_[i] >= 0)
      px[kFirstBit + bit_at_[i]] += w;
    else if (beyond_[i])
      px[kBeyond] += w;
    else
      px[kFixed] += w * fixed_[i];
  };
  for (int Y = 0; Y < Hh; ++Y) {
    float* row = model.ptr<float>(Y);
    for (int X = 0; X < W; ++X) {
      float* px = row + static_cast<std::ptrdiff_t>(X) * C;
      // A pixel whose four corners fall in one cell lies wholly in it (the homography keeps the
      // pixel's square convex, and the cell is convex): most pixels need no sub-samples.
      int whole = -2;  // the cell's index, -1 beyond the tag image
      for (int b = 0; b <= 1 && whole != -3; ++b)
        for (int a = 0; a <= 1; ++a) {
          const int c = cell_at(apply(Hi, R.x + (X + a) * fx - 0.5, R.y + (Y + b) * fy - 0.5));
          if (whole == -2) whole = c;
          else if (c != whole) {
            whole = -3;
            break;
          }
        }
      if (whole != -3) {
        add_cover(px, whole, 1.f);
      } else {
        for (int b = 0; b < kSuper; ++b)
          for (int a = 0; a < kSuper; ++a)
            add_cover(px, cell_at(apply(Hi, R.x + (X + (a + 0.5) / kSuper) * fx - 0.5, R.y + (Y + (b + 0.5) / kSuper) * fy - 0.5)), w1);
      }
      const cv::Point2d uc = apply(Hi, R.x + (X + 0.5) * fx - 0.5, R.y + (Y + 0.5) * fy - 0.5);
      if (uc.x >= fit_lo_ && uc.x <= fit_hi_ && uc.y >= fit_lo_ && uc.y <= fit_hi_ && valid.at<float>(Y, X) > 0.999f)
        fitted.push_back(Y * W + X);
    }
  }
  const int m = static_cast<int>(fitted.size());
  out.pixels = m;
  if (m < kMinPixels) return out;
  std::vector<double> y(static_cast<std::size_t>(m));
  double y1s = 0, yy = 0;
  for (int j = 0; j < m; ++j) {
    y[static_cast<std::size_t>(j)] = obs.ptr<float>()[fitted[static_cast<std::size_t>(j)]];
    y1s += y[static_cast<std::size_t>(j)];
    yy += y[static_cast<std::size_t>(j)] * y[static_cast<std::size_t>(j)];
  }
  const double var = yy / m - (y1s / m) * (y1s / m);
  if (!(var > 1e-6)) return out;

  const std::size_t R4 = words_.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> best(R4, inf), any(R4, inf);  // least residual per (code, rotation): gain > 0 / any gain
  std::vector<int> best_sigma(R4, 0);
  std::vector<double> G(static_cast<std::size_t>(nbits * nbits)), Ky(static_cast<std::size_t>(nbits)),
      K1(static_cast<std::size_t>(nbits)), Kf(static_cast<std::size_t>(nbits)), Ko(static_cast<std::size_t>(nbits));
  std::vector<double> k(static_cast<std::size_t>(nbits));
  std::vector<int> idx(static_cast<std::size_t>(nbits));
  cv::Mat blurred;
  for (int h = 0; h < static_cast<int>(sigmas.size()); ++h) {
    const double sg = sigmas[static_cast<std::size_t>(h)];
    cv::GaussianBlur(model, blurred, cv::Size(), sg, sg, cv::BORDER_REPLICATE);
    std::fill(G.begin(), G.end(), 0.0);
    std::fill(Ky.begin(), Ky.end(), 0.0), std::fill(K1.begin(), K1.end(), 0.0);
    std::fill(Kf.begin(), Kf.end(), 0.0), std::fill(Ko.begin(), Ko.end(), 0.0);
    double ff = 0, fo = 0, oo = 0, f1 = 0, o1 = 0, fyv = 0, oy = 0;
    for (int j = 0; j < m; ++j) {
      const float* px = blurred.ptr<float>() + static_cast<std::ptrdiff_t>(fitted[static_cast<std::size_t>(j)]) * C;
      const double f = px[kFixed], o = px[kBeyond], yj = y[static_cast<std::size_t>(j)];
      ff += f * f, fo += f * o, oo += o * o, f1 += f, o1 += o, fyv += f * yj, oy += o * yj;
      // The bits that reach this pixel (the blur's tails below 1e-6 of a pixel's cover are left out).
      int nz = 0;
      for (int a = 0; a < nbits; ++a)
        if (px[kFirstBit + a] > 1e-6f) idx[static_cast<std::size_t>(nz)] = a, k[static_cast<std::size_t>(nz++)] = px[kFirstBit + a];
      for (int x = 0; x < nz; ++x) {
        const int a = idx[static_cast<std::size_t>(x)];
        const double ka = k[static_cast<std::size_t>(x)];
        Ky[static_cast<std::size_t>(a)] += ka * yj, K1[static_cast<std::size_t>(a)] += ka;
        Kf[static_cast<std::size_t>(a)] += ka * f, Ko[static_cast<std::size_t>(a)] += ka * o;
        double* g = &G[static_cast<std::size_t>(a * nbits)];
        for (int z = x; z < nz; ++z) g[idx[static_cast<std::size_t>(z)]] += ka * k[static_cast<std::size_t>(z)];
      }
    }
    for (int a = 0; a < nbits; ++a)
      for (int b = 0; b < a; ++b) G[static_cast<std::size_t>(a * nbits + b)] = G[static_cast<std::size_t>(b * nbits + a)];
    // Each code's sums over its white bits, from tables over the bits' nibbles: b' G b is the sum,
    // over pairs of nibbles (p, q), of G's block summed over the white bits of both; the linear
    // terms sum over single nibbles. 45 lookups for tag36h11's 36 bits instead of 324 products.
    const int P = (nbits + 3) / 4;
    auto bits_of = [&](int p, int a, int* out_bits) {
      int c = 0;
      for (int t = 0; t < 4; ++t)
        if ((a >> t) & 1 && 4 * p + t < nbits) out_bits[c++] = 4 * p + t;
      return c;
    };
    std::vector<double> quad(static_cast<std::size_t>(P * P * 256), 0.0);
    std::vector<cv::Vec4d> lin(static_cast<std::size_t>(P * 16));
    for (int p = 0; p < P; ++p)
      for (int a = 0; a < 16; ++a) {
        int ia[4];
        const int na = bits_of(p, a, ia);
        cv::Vec4d l(0, 0, 0, 0);
        for (int x = 0; x < na; ++x) {
          const std::size_t i = static_cast<std::size_t>(ia[x]);
          l += cv::Vec4d(Kf[i], K1[i], Ky[i], Ko[i]);
        }
        lin[static_cast<std::size_t>(p * 16 + a)] = l;
        for (int q = p; q < P; ++q)
          for (int b = 0; b < 16; ++b) {
            int ib[4];
            const int nbq = bits_of(q, b, ib);
            double g = 0.0;
            for (int x = 0; x < na; ++x)
              for (int y = 0; y < nbq; ++y) g += G[static_cast<std::size_t>(ia[x] * nbits + ib[y])];
            quad[static_cast<std::size_t>((p * 16 + a) * P * 16 + q * 16 + b)] = p == q ? g : 2 * g;
          }
      }
    for (std::size_t r = 0; r < R4; ++r) {
      const std::uint64_t w = words_[r];
      int nib[16];
      for (int p = 0; p < P; ++p) nib[p] = static_cast<int>((w >> (4 * p)) & 0xF);
      double bgb = 0.0;
      cv::Vec4d l(0, 0, 0, 0);
      for (int p = 0; p < P; ++p) {
        l += lin[static_cast<std::size_t>(p * 16 + nib[p])];
        const double* row = &quad[static_cast<std::size_t>((p * 16 + nib[p]) * P * 16)];
        for (int q = p; q < P; ++q) bgb += row[q * 16 + nib[q]];
      }
      // The normal equations of pixels = offset + gain * (fixed + bits) + beyond * level, solved
      // by Cramer's rule (symmetric 3 x 3).
      const double uu = ff + 2 * l[0] + bgb, u1 = f1 + l[1], uy = fyv + l[2], uo = fo + l[3];
      const double a00 = m, a01 = u1, a02 = o1, a11 = uu, a12 = uo, a22 = oo;
      const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
      const double det = a00 * c00 + a01 * c01 + a02 * c02;
      if (!(std::abs(det) > 1e-9 * m * std::max(uu, 1.0) * std::max(oo, 1e-3))) continue;
      const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
      const double r0 = y1s, r1 = uy, r2v = oy;
      const double b0 = (c00 * r0 + c01 * r1 + c02 * r2v) / det, bg = (c01 * r0 + c11 * r1 + c12 * r2v) / det,
                   bo = (c02 * r0 + c12 * r1 + c22 * r2v) / det;
      const double res = std::max(yy - (b0 * r0 + bg * r1 + bo * r2v), 0.0);
      if (res < any[r]) any[r] = res;
      if (bg > 0 && res < best[r]) best[r] = res, best_sigma[r] = h;
    }
  }
  std::size_t b1 = R4;
  for (std::size_t r = 0; r < R4; ++r)
    if (best[r] < inf && (b1 == R4 || best[r] < best[b1])) b1 = r;
  if (b1 == R4) return out;
  double r2 = inf;  // the next nearest (code, rotation), whatever its gain's sign
  for (std::size_t r = 0; r < R4; ++r)
    if (r != b1) r2 = std::min(r2, any[r]);
  const double r1 = std::max(best[b1], 1e-9 * m);
  out.id = static_cast<int>(b1 / 4);
  out.rotation = static_cast<int>(b1 % 4);
  out.sigma_px = sigmas[static_cast<std::size_t>(best_sigma[b1])] / s;
  out.explained = 1.0 - r1 / m / var;
  out.log_ratio = std::isfinite(r2) ? 0.5 * m * std::log(std::max(r2, r1) / r1) : 0.0;
  out.refusal = BlurredRefusal::kNone;
  return out;
}

std::optional<BlurredLimits> BlurredCodeReader::default_limits(const std::string& family) {
  // calibrate-blurred-read on data/agnostic/val_0000000 (290 images; docs/model.md): the most
  // positives read with no negative accepted, at this and the next smaller min_log_ratio; then
  // the yolov8 detector on the same split: tagStandard41h12's 0.6 gave false detections there
  // (precision 0.949), its min_explained raised to the grid's next at which none remain (0.8).
  CodeReader check(family, 0);  // throws for a family the reader cannot read
  (void)check;
  if (family == "tag36h11") return BlurredLimits{120, 0.8};
  if (family == "tag25h9") return BlurredLimits{15, 0.85};
  if (family == "tagStandard41h12") return BlurredLimits{80, 0.8};
  if (family == "tag16h5") return BlurredLimits{15, 0.8};
  return std::nullopt;
}

}  // namespace yolotag::apriltag
