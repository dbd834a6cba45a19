#pragma once
// Reading a marker's id from four corners alone: the family's code bits are sampled through
// the homography of the corners and matched against the family's code book, under the four
// rotations, by Hamming distance. For markers libapriltag finds no quad for (blur, low
// contrast) but whose corners another detector (the yolov8 network) gives. The reference is
// plugins/detectors/yolov8/train/gen/code_decode.py; the two agree on the fixtures in
// plugins/detectors/yolov8/tests/data/code_decode (a test).
//
// Geometry: the corners (framework order TL, TR, BR, BL; OpenCV pixels) are the outer corners
// of the square of width_at_border cells, which in the family's image (row 0 at the top) spans
// cells [b, b + w], b = (total_width - width_at_border) / 2. Code bit i (most significant
// first, as libapriltag) is cell (bit_x[i] + b, bit_y[i] + b); white = 1. Each cell is sampled
// as the mean of a 3x3 grid over its central half (bilinear). Threshold: a plane a + b x + c y
// fitted to each of the two rings every code shares (just inside the square's edge: black, just
// outside: white; swapped for reversed-border families); a bit is 1 where its sample is above
// the mean of the two planes, so the threshold follows lighting gradients.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace yolotag::apriltag {

struct CodeReading {
  bool ok = false;     // a code within max_hamming of the sampled bits, and white brighter than black
  int id = -1;         // -1 unless ok
  // k: the code matched after turning the sampled bits k quarter turns; the marker's true
  // corners are then given[(i + k) % 4] for i = 0..3 (0 when the corners came in the tag's
  // order). -1 unless ok.
  int rotation = -1;
  int hamming = 0;        // read, read_among: of the best match (also when rejected)
  double contrast = 0.0;  // mean white - black at the bits (grey levels)
  double margin = 0.0;    // mean |sample - threshold| / contrast over the bits
  // read_soft only: the soft distance of the nearest (code, rotation), and how much further the
  // next nearest pair lies.
  double soft_distance = 0.0;
  double soft_gap = 0.0;
};

// Acceptance of a soft-decision read (CodeReader::read_soft).
struct SoftLimits {
  double max_distance = 0.0;  // the nearest code's soft distance at most this
  double min_gap = 0.0;       // the next nearest (code, rotation) at least this much further
};

class CodeReader {
 public:
  // Throws std::invalid_argument for an unknown family or one without a square border
  // (has_square_border), or max_hamming outside 0..3.
  CodeReader(const std::string& family, int max_hamming);

  // `grey` CV_8UC1; corners as the caller believes them (any cyclic order, clockwise on
  // screen). Samples outside the image are clamped to its edge.
  CodeReading read(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const;

  // The same reading matched against the codes of `ids` only (e.g. the ids of the pipeline's
  // map), accepting up to `max_hamming` bit errors (0..16): with a few candidate codes a larger
  // distance is as safe as a small one over the whole code book (default_max_hamming_among).
  // Ids outside the family are ignored.
  CodeReading read_among(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, const std::vector<int>& ids,
                         int max_hamming) const;

  // Soft-decision reading, for crops the bit-by-bit read rejects (blur leaves bits near the
  // threshold). Each bit's sample becomes a level z in [-1, 1]: (sample - threshold) / half of
  // white - black there, clipped. A code's soft distance is the sum over the bits of how far the
  // level lies on the wrong side (max(0, -z) where the code has white, max(0, z) where black): a
  // bit read clearly wrong costs 1 as in the Hamming distance, one left near the threshold little.
  // Accepted (ok) when the nearest (code, rotation) is within limits.max_distance, every other
  // pair at least limits.min_gap further, and white brighter than black. Reference:
  // code_decode.py soft_decode. Throws std::invalid_argument for negative limits.
  CodeReading read_soft(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, const SoftLimits& limits) const;
  // The limits chosen for `family` on a validation chunk by train/gen/calibrate_soft_decode.py
  // (the most markers read with no random quad, one-cell-shifted quad or other family's marker
  // accepted, with a step of room): tag36h11 2.5 / 2, tag25h9 1 / 2, tagStandard41h12 2.5 / 1.5.
  // None for tag16h5: its 30 short codes are too close for any limit to read more than the
  // Hamming read without accepting random quads. Throws like the constructor.
  static std::optional<SoftLimits> default_soft_limits(const std::string& family);
  // The soft-decision read against the codes of `ids` only (e.g. the map's; ids outside the
  // family are ignored): the next nearest pair is among those codes and their rotations, so
  // with few candidates a wider max_distance keeps the same risk (the yolov8 detector's
  // map_soft_max_distance / map_soft_min_gap, chosen on validation).
  CodeReading read_soft_among(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                              const std::vector<int>& ids, const SoftLimits& limits) const;

  // The corners in the tag's own order for a reading: given[(i + rotation) % 4].
  static std::array<cv::Point2d, 4> tag_corners(const std::array<cv::Point2d, 4>& given, int rotation);

  const std::string& family() const { return family_; }
  // The layout, for other readers of the same codes (BlurredCodeReader): per code bit in the
  // sampled order, its cell in the family image; rotation k's permutation (code bit i, most
  // significant first, is sampled bit permutation(k)[i]); the family's code words.
  const std::vector<cv::Point2i>& bit_cells() const { return bit_cells_; }
  const std::vector<int>& permutation(int k) const { return perms_.at(static_cast<std::size_t>(k)); }
  const std::vector<std::uint64_t>& codes() const { return codes_; }
  int border_start() const { return border_start_; }
  int width_at_border() const { return width_at_border_; }
  // The square is lighter than its surround (tagStandard41h12), not the usual black on white.
  bool reversed_border() const { return reversed_border_; }

  // The bit errors a reader of `family` accepts by default: the most, up to 2, at which a
  // pattern of random bits falls within that distance of one of the family's codes (under any
  // of the 4 rotations) with a chance of at most 5 %, ncodes * 4 * sum_{i<=h} C(nbits, i) / 2^nbits.
  // tag16h5 (30 codes of 16 bits): 1 (3.1 %; 2 would accept 25 %); tag25h9, tag36h11,
  // tagStandard41h12: 2 (0.14 %, 0.002 %, 0.0003 %). Throws like the constructor.
  static int default_max_hamming(const std::string& family);
  // That chance for `family` at `max_hamming`.
  static double random_match_chance(const std::string& family, int max_hamming);
  // For read_among(ids): the most bit errors at which no pattern lies that close to two of the
  // codes (under any rotations: half their least distance, rounded down, so a read is never
  // ambiguous) and random bits match one of them with a chance of at most 5 %
  // (len(ids) * 4 * sum_{i<=h} C(nbits, i) / 2^nbits). 8 ids of tag36h11: 5 or more.
  int default_max_hamming_among(const std::vector<int>& ids) const;

 private:
  std::string family_;
  int max_hamming_ = 2;
  bool reversed_border_ = false;
  int border_start_ = 0, width_at_border_ = 0;
  int nbits_ = 0;
  std::vector<cv::Point2i> bit_cells_;         // per code bit, the cell in the family image
  std::array<std::vector<int>, 4> perms_;      // per rotation: code bit i is sampled bit perms_[k][i]
  std::vector<cv::Point2i> inner_, outer_;     // the rings just inside / outside the square's edge
  std::vector<std::uint64_t> codes_;

  // Per code bit (sampled order): its sample, the threshold there, and white - black there.
  struct Samples {
    std::vector<double> value, threshold, span;
  };
  Samples sample(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const;
  // The bits sampled through the corners (sampled order) and the reading's contrast and margin.
  std::vector<int> sample_bits(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, CodeReading* out) const;
  // read_soft over `candidates` (indices into codes_).
  CodeReading soft_match(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                         const std::vector<int>& candidates, const SoftLimits& limits) const;
  // The nearest of `candidates` (indices into codes_) under the 4 rotations: sets hamming, and
  // ok, id and rotation when within max_hamming and the contrast is positive.
  void match(const std::vector<int>& bits, const std::vector<int>& candidates, int max_hamming, CodeReading* out) const;
  // The sampled bits read in rotation k as a code word, most significant bit first.
  std::uint64_t word_at(const std::vector<int>& bits, int k) const;
  // The ids that are codes of the family, in their order.
  std::vector<int> in_family(const std::vector<int>& ids) const;
  std::vector<int> all_codes_;  // 0..ncodes-1
};

}  // namespace yolotag::apriltag
