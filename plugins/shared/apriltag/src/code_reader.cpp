#include "yolotag/apriltag/code_reader.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::apriltag {
namespace {

// Bilinear interpolation with the reference's clamping (a sample never reads past the last
// pixel: x in [0, w - 1.001]).
double bilinear(const cv::Mat& g, double x, double y) {
  x = std::clamp(x, 0.0, g.cols - 1.001);
  y = std::clamp(y, 0.0, g.rows - 1.001);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const std::uint8_t* r0 = g.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = g.ptr<std::uint8_t>(y0 + 1);
  return r0[x0] * (1 - fx) * (1 - fy) + r0[x0 + 1] * fx * (1 - fy) + r1[x0] * (1 - fx) * fy + r1[x0 + 1] * fx * fy;
}

// Mean of a 3x3 grid over the central half of each cell, through the homography H (cells -> pixels).
std::vector<double> sample_cells(const cv::Mat& grey, const cv::Matx33d& H, const std::vector<cv::Point2i>& cells) {
  static constexpr double kOff[3] = {-0.25, 0.0, 0.25};
  std::vector<double> out;
  out.reserve(cells.size());
  for (const cv::Point2i& c : cells) {
    double sum = 0.0;
    for (double oy : kOff)
      for (double ox : kOff) {
        const double cx = c.x + 0.5 + ox, cy = c.y + 0.5 + oy;
        const double w = H(2, 0) * cx + H(2, 1) * cy + H(2, 2);
        sum += bilinear(grey, (H(0, 0) * cx + H(0, 1) * cy + H(0, 2)) / w, (H(1, 0) * cx + H(1, 1) * cy + H(1, 2)) / w);
      }
    out.push_back(sum / 9.0);
  }
  return out;
}

// Least-squares plane v = a + b x + c y over the cells' centres.
cv::Vec3d fit_plane(const std::vector<cv::Point2i>& cells, const std::vector<double>& v) {
  cv::Mat A(static_cast<int>(cells.size()), 3, CV_64F), b(static_cast<int>(cells.size()), 1, CV_64F);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int r = static_cast<int>(i);
    A.at<double>(r, 0) = 1.0;
    A.at<double>(r, 1) = cells[i].x + 0.5;
    A.at<double>(r, 2) = cells[i].y + 0.5;
    b.at<double>(r, 0) = v[i];
  }
  cv::Mat x;
  cv::solve(A, b, x, cv::DECOMP_SVD);
  return {x.at<double>(0), x.at<double>(1), x.at<double>(2)};
}

double plane_at(const cv::Vec3d& p, const cv::Point2i& c) { return p[0] + p[1] * (c.x + 0.5) + p[2] * (c.y + 0.5); }

// The chance that random bits lie within max_hamming of one of `ncodes` codes of `nbits` bits
// under one of the 4 rotations: ncodes * 4 * sum_{i<=h} C(nbits, i) / 2^nbits.
double chance_within(std::size_t ncodes, int nbits, int max_hamming) {
  double ball = 0.0, choose = 1.0;  // sum of C(nbits, i) for i <= max_hamming
  for (int i = 0; i <= max_hamming; ++i) {
    ball += choose;
    choose = choose * (nbits - i) / (i + 1);
  }
  return std::min(1.0, static_cast<double>(ncodes) * 4.0 * ball / std::ldexp(1.0, nbits));
}

}  // namespace

double CodeReader::random_match_chance(const std::string& family, int max_hamming) {
  if (!has_square_border(family))
    throw std::invalid_argument("code reading needs a square-border family; '" + family + "' is not one of " +
                                join_names(square_border_family_names()));
  const FamilyPtr f = create_family(family);
  return chance_within(f->ncodes, static_cast<int>(f->nbits), max_hamming);
}

int CodeReader::default_max_hamming(const std::string& family) {
  int h = 0;
  while (h < 2 && random_match_chance(family, h + 1) <= 0.05) ++h;
  return h;
}

CodeReader::CodeReader(const std::string& family, int max_hamming) : family_(family), max_hamming_(max_hamming) {
  if (!has_square_border(family))
    throw std::invalid_argument("code reading needs a square-border family; '" + family + "' is not one of " +
                                join_names(square_border_family_names()));
  if (max_hamming < 0 || max_hamming > 3)
    throw std::invalid_argument("max_hamming " + std::to_string(max_hamming) + " is outside 0..3");
  const FamilyPtr f = create_family(family);
  reversed_border_ = f->reversed_border;
  width_at_border_ = f->width_at_border;
  border_start_ = (f->total_width - f->width_at_border) / 2;
  nbits_ = static_cast<int>(f->nbits);
  const int n = f->total_width, bs = border_start_, wb = width_at_border_;
  std::map<std::pair<int, int>, int> bit_at;
  for (int i = 0; i < nbits_; ++i) {
    const cv::Point2i c(static_cast<int>(f->bit_x[i]) + bs, static_cast<int>(f->bit_y[i]) + bs);
    bit_cells_.push_back(c);
    bit_at[{c.x, c.y}] = i;
  }
  // Turning the sampled grid a quarter turn maps cell (x, y) to (n - 1 - y, x).
  for (int k = 0; k < 4; ++k) {
    perms_[static_cast<std::size_t>(k)].resize(static_cast<std::size_t>(nbits_));
    for (int i = 0; i < nbits_; ++i) {
      int x = bit_cells_[static_cast<std::size_t>(i)].x, y = bit_cells_[static_cast<std::size_t>(i)].y;
      for (int t = 0; t < k; ++t) {
        const int nx = n - 1 - y;
        y = x;
        x = nx;
      }
      perms_[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = bit_at.at({x, y});
    }
  }
  for (int r = bs; r < bs + wb; ++r)
    for (int c = bs; c < bs + wb; ++c)
      if (r == bs || r == bs + wb - 1 || c == bs || c == bs + wb - 1) inner_.emplace_back(c, r);
  for (int r = bs - 1; r < bs + wb + 1; ++r)
    for (int c = bs - 1; c < bs + wb + 1; ++c)
      if (r == bs - 1 || r == bs + wb || c == bs - 1 || c == bs + wb) outer_.emplace_back(c, r);
  codes_.assign(f->codes, f->codes + f->ncodes);
  all_codes_.resize(codes_.size());
  for (std::size_t c = 0; c < codes_.size(); ++c) all_codes_[c] = static_cast<int>(c);
}

CodeReader::Samples CodeReader::sample(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const {
  CV_Assert(grey.type() == CV_8UC1 && grey.cols >= 2 && grey.rows >= 2);
  const cv::Matx33d H = cells_to_image(border_start_, width_at_border_, corners);

  Samples s;
  s.value = sample_cells(grey, H, bit_cells_);
  const std::vector<double> vin = sample_cells(grey, H, inner_), vout = sample_cells(grey, H, outer_);
  const bool rev = reversed_border_;
  const cv::Vec3d pb = rev ? fit_plane(outer_, vout) : fit_plane(inner_, vin);
  const cv::Vec3d pw = rev ? fit_plane(inner_, vin) : fit_plane(outer_, vout);
  s.threshold.resize(s.value.size());
  s.span.resize(s.value.size());
  for (std::size_t i = 0; i < s.value.size(); ++i) {
    const double blk = plane_at(pb, bit_cells_[i]), wht = plane_at(pw, bit_cells_[i]);
    s.threshold[i] = (blk + wht) / 2;
    s.span[i] = wht - blk;
  }
  return s;
}

std::vector<int> CodeReader::sample_bits(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                         CodeReading* out) const {
  const Samples s = sample(grey, corners);
  std::vector<int> bits(static_cast<std::size_t>(nbits_));
  double contrast = 0.0;
  for (std::size_t i = 0; i < bits.size(); ++i) {
    contrast += s.span[i];
    bits[i] = s.value[i] > s.threshold[i] ? 1 : 0;
  }
  contrast /= static_cast<double>(bits.size());
  out->contrast = contrast;
  if (contrast > 0) {
    double m = 0.0;
    for (std::size_t i = 0; i < bits.size(); ++i) m += std::abs(s.value[i] - s.threshold[i]);
    out->margin = m / static_cast<double>(bits.size()) / std::max(std::abs(contrast), 1e-6);
  }
  return bits;
}

CodeReading CodeReader::read_soft(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                  const SoftLimits& limits) const {
  return soft_match(grey, corners, all_codes_, limits);
}

CodeReading CodeReader::read_soft_among(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                        const std::vector<int>& ids, const SoftLimits& limits) const {
  return soft_match(grey, corners, in_family(ids), limits);
}

CodeReading CodeReader::soft_match(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                   const std::vector<int>& candidates, const SoftLimits& limits) const {
  if (!(limits.max_distance >= 0) || !(limits.min_gap >= 0))
    throw std::invalid_argument("soft read limits must be >= 0 (max_distance " + std::to_string(limits.max_distance) +
                                ", min_gap " + std::to_string(limits.min_gap) + ")");
  const Samples s = sample(grey, corners);
  const std::size_t n = s.value.size();
  std::vector<double> level(n);
  double contrast = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    level[i] = std::clamp((s.value[i] - s.threshold[i]) / (std::max(s.span[i], 1e-6) / 2), -1.0, 1.0);
    contrast += s.span[i];
  }
  CodeReading out;
  out.contrast = contrast / static_cast<double>(n);
  // A code's soft distance is the sum of |z| over the bits where it and the levels' signs
  // disagree (z = 0 costs nothing either way), so at least the sum of the h smallest |z|, h its
  // Hamming distance to those signs: a (code, rotation) whose bound is no nearer than the second
  // nearest so far cannot be one of the two nearest, and its distance is not summed. Exact.
  std::vector<double> magnitude(n), smallest(n);
  std::vector<int> sign_bits(n);
  for (std::size_t i = 0; i < n; ++i) {
    magnitude[i] = std::abs(level[i]);
    sign_bits[i] = level[i] > 0 ? 1 : 0;
  }
  smallest = magnitude;
  std::sort(smallest.begin(), smallest.end());
  std::vector<double> bound(n + 1, 0.0);  // bound[h]: the sum of the h smallest |z|
  for (std::size_t h = 0; h < n; ++h) bound[h + 1] = bound[h] + smallest[h];
  double best = std::numeric_limits<double>::infinity(), second = best;
  int best_c = -1, best_k = -1;
  for (int k = 0; k < 4; ++k) {
    const std::vector<int>& perm = perms_[static_cast<std::size_t>(k)];
    const std::uint64_t word = word_at(sign_bits, k);
    for (const int ci : candidates) {
      const std::size_t c = static_cast<std::size_t>(ci);
      const std::uint64_t mismatch = codes_[c] ^ word;
      if (bound[std::bitset<64>(mismatch).count()] >= second) continue;
      double d = 0.0;
      for (std::size_t i = 0; i < n; ++i)  // code bit i (most significant first) sits at bit n - 1 - i
        if ((mismatch >> (n - 1 - i)) & 1u) d += magnitude[static_cast<std::size_t>(perm[i])];
      if (d < best) {
        second = best;
        best = d, best_c = static_cast<int>(c), best_k = k;
      } else if (d < second) {
        second = d;
      }
    }
  }
  out.soft_distance = best;
  out.soft_gap = second - best;
  out.ok = out.contrast > 0 && best_c >= 0 && best <= limits.max_distance && out.soft_gap >= limits.min_gap;
  if (out.ok) out.id = best_c, out.rotation = best_k;
  return out;
}

std::optional<SoftLimits> CodeReader::default_soft_limits(const std::string& family) {
  if (!has_square_border(family))
    throw std::invalid_argument("code reading needs a square-border family; '" + family + "' is not one of " +
                                join_names(square_border_family_names()));
  if (family == "tag36h11") return SoftLimits{2.5, 2.0};
  if (family == "tag25h9") return SoftLimits{1.0, 2.0};
  if (family == "tagStandard41h12") return SoftLimits{2.5, 1.5};
  return std::nullopt;
}

std::uint64_t CodeReader::word_at(const std::vector<int>& bits, int k) const {
  std::uint64_t word = 0;  // the sampled bits read in rotation k, most significant first
  for (int i = 0; i < nbits_; ++i)
    word = (word << 1) | static_cast<std::uint64_t>(bits[static_cast<std::size_t>(
                             perms_[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)])]);
  return word;
}

std::vector<int> CodeReader::in_family(const std::vector<int>& ids) const {
  std::vector<int> out;
  for (const int id : ids)
    if (id >= 0 && id < static_cast<int>(codes_.size())) out.push_back(id);
  return out;
}

void CodeReader::match(const std::vector<int>& bits, const std::vector<int>& candidates, int max_hamming,
                       CodeReading* out) const {
  int best_d = std::numeric_limits<int>::max(), best_i = -1, best_k = -1;
  for (int k = 0; k < 4; ++k) {
    const std::uint64_t word = word_at(bits, k);
    for (const int c : candidates) {
      const int d = static_cast<int>(std::bitset<64>(codes_[static_cast<std::size_t>(c)] ^ word).count());
      if (d < best_d) best_d = d, best_i = c, best_k = k;
    }
  }
  out->hamming = best_d;
  out->ok = out->contrast > 0 && best_i >= 0 && best_d <= max_hamming;
  if (out->ok) out->id = best_i, out->rotation = best_k;
}

CodeReading CodeReader::read(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const {
  CodeReading out;
  const std::vector<int> bits = sample_bits(grey, corners, &out);
  match(bits, all_codes_, max_hamming_, &out);
  return out;
}

CodeReading CodeReader::read_among(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                   const std::vector<int>& ids, int max_hamming) const {
  if (max_hamming < 0 || max_hamming > 16)
    throw std::invalid_argument("max_hamming " + std::to_string(max_hamming) + " is outside 0..16");
  CodeReading out;
  const std::vector<int> bits = sample_bits(grey, corners, &out);
  match(bits, in_family(ids), max_hamming, &out);
  return out;
}

int CodeReader::default_max_hamming_among(const std::vector<int>& ids) const {
  const std::vector<int> candidates = in_family(ids);
  if (candidates.empty()) return 0;
  // Least distance between two of the codes, or a code and its own turned copies: the bits a
  // marker of code a shows unturned, matched against every (code, rotation) but (a, 0).
  int least = nbits_;
  for (const int a : candidates) {
    std::vector<int> bits(static_cast<std::size_t>(nbits_));
    for (int i = 0; i < nbits_; ++i)
      bits[static_cast<std::size_t>(perms_[0][static_cast<std::size_t>(i)])] =
          static_cast<int>((codes_[static_cast<std::size_t>(a)] >> (nbits_ - 1 - i)) & 1u);
    for (int k = 0; k < 4; ++k) {
      const std::uint64_t word = word_at(bits, k);
      for (const int c : candidates) {
        if (c == a && k == 0) continue;
        least = std::min(least, static_cast<int>(std::bitset<64>(codes_[static_cast<std::size_t>(c)] ^ word).count()));
      }
    }
  }
  int h = 0;
  while (h < 16 && 2 * (h + 1) + 1 <= least && chance_within(candidates.size(), nbits_, h + 1) <= 0.05) ++h;
  return h;
}

std::array<cv::Point2d, 4> CodeReader::tag_corners(const std::array<cv::Point2d, 4>& given, int rotation) {
  std::array<cv::Point2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) out[i] = given[(i + static_cast<std::size_t>(rotation)) % 4];
  return out;
}

}  // namespace yolotag::apriltag
