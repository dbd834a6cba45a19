#pragma once
// Reading the code of a marker blurred across its cells by maximum likelihood over the family's
// code book. Sampling each cell (CodeReader) fails once blur mixes a cell with its neighbours:
// a black bit between white ones reads grey. The image of the marker is instead modelled whole,
// as what the camera would see of each (code, rotation): the family's tag image mapped into the
// frame through the corners' homography, blurred by a Gaussian, under a gain and an offset, with
// what lies beyond the tag image (margin, wall) at a level of its own. The model is linear in
// the code's bits, so the lighting is solved for every code in closed form and the residual of
// all of them costs one quadratic form each. The nearest code is accepted when it explains the
// pixels well and the next nearest (code, rotation) explains them clearly worse (a likelihood
// ratio). The blur is one of three isotropic widths (the best per code): on the generalisation
// set's blurred markers, through their true corners, 22 blurs (6 isotropic, 16 elongated like
// motion streaks) read 0.888 against these three's 0.879 (train/gen/blurred_read.py).
//
// Two checks guard an accepted read, against what else the pixels could be: the quad shifted by
// one cell along either edge (corners a cell off read a code too, from the marker's own cells)
// and the other families' codes through the same quad (a one-class network finds every
// family's markers): the read is refused when any of those explains the pixels better.
//
// Large markers are read at a resolution where they are kTargetSidePx across (the blur's
// width relative to a cell is what matters, and the cost grows with the pixels).

#include <array>
#include <memory>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "yolotag/apriltag/code_reader.hpp"

namespace yolotag::apriltag {

struct BlurredLimits {
  // 0.5 * pixels * ln(residual of the next nearest (code, rotation) / the nearest's), at least
  double min_log_ratio = 0.0;
  // 1 - the nearest code's residual variance / the pixels' variance, at least
  double min_explained = 0.0;
};

enum class BlurredRefusal {
  kNone,              // accepted
  kNoFit,             // too few pixels in the image, or a degenerate quad
  kLimits,            // log ratio or explained below the limits
  kShiftedFitsBetter, // a quad one cell over explains the pixels better
  kRivalFitsBetter,   // another family's code explains them better
};

// Which alternatives an accepted read is checked against. The shifted quads matter for corners
// given as they are (a network's: a cell off reads the marker's own cells as a code); corners
// fitted to the read code's image (read_blurred_marker) are not a cell off, and on validation the
// shifted check refused nothing more there.
enum class BlurredGuards { kShiftedAndRivals, kRivalsOnly };

struct BlurredReading {
  bool ok = false;
  BlurredRefusal refusal = BlurredRefusal::kNoFit;
  int id = -1;        // of the nearest code (also when rejected; -1 when nothing was fitted)
  int rotation = -1;  // as CodeReading::rotation
  double log_ratio = 0.0;
  double explained = 0.0;
  double sigma_px = 0.0;  // the nearest code's blur, in the frame's pixels
  int pixels = 0;         // fitted (at the working resolution)
};

class BlurredCodeReader {
 public:
  static constexpr double kTargetSidePx = 32.0;

  // `rivals`: the other families whose markers may lie in the frames (the guard above); the
  // family itself among them is ignored. Throws like CodeReader's constructor, for `family` or
  // any rival.
  explicit BlurredCodeReader(const std::string& family, const std::vector<std::string>& rivals = {});
  ~BlurredCodeReader();
  BlurredCodeReader(BlurredCodeReader&&) noexcept;
  BlurredCodeReader& operator=(BlurredCodeReader&&) noexcept;

  // `grey` CV_8UC1; corners as CodeReader::read takes them. Pixels outside the image are left
  // out of the fit; kNoFit (id -1) when fewer than 30 remain or the quad is degenerate.
  // Throws std::invalid_argument for negative limits.
  BlurredReading read(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, const BlurredLimits& limits,
                      BlurredGuards guards = BlurredGuards::kShiftedAndRivals) const;

  // The nearest code and its statistics, without limits or guards (refusal kNone or kNoFit).
  BlurredReading fit(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const;
  // The same under one blur only, of `sigma_px` frame pixels (> 0; a third of fit's cost): the
  // guards' alternatives at the read's own blur, a first guess of the code. Throws
  // std::invalid_argument for sigma_px <= 0.
  BlurredReading fit_at(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, double sigma_px) const;
  // Under the middle width only: a first guess of the code, to fit the corners to.
  BlurredReading guess(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners) const;
  // The guards of an accepted read: kNone, kShiftedFitsBetter or kRivalFitsBetter.
  BlurredRefusal guard(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, const BlurredReading& r,
                       BlurredGuards guards = BlurredGuards::kShiftedAndRivals) const;

  // The limits chosen for `family` on a validation chunk (train/gen/blurred_read.py calibrate):
  // see the definition. None where no limit reads markers without accepting negatives.
  static std::optional<BlurredLimits> default_limits(const std::string& family);

  const std::string& family() const { return layout_.family(); }

 private:
  // sigma_px < 0: the three widths; 0: the middle one; > 0: that blur (frame pixels).
  BlurredReading fit_blurs(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners, double sigma_px) const;

  CodeReader layout_;
  std::vector<BlurredCodeReader> rivals_;
  int total_width_ = 0;
  std::vector<int> bit_at_;       // per family-image cell (row-major): its code bit (sampled order), or -1
  std::vector<float> fixed_;      // per cell: its colour (0..1) where it is not a bit and not the outer ring
  std::vector<char> beyond_;      // per cell: the outer ring's non-bit cells (margin: whatever it is)
  double fit_lo_ = 0.0, fit_hi_ = 0.0;  // fitted: pixels whose cell coordinates lie in [lo, hi]^2
  std::vector<std::uint64_t> words_;  // row 4 c + k: the sampled bits that are white for code c turned k times
};

}  // namespace yolotag::apriltag
