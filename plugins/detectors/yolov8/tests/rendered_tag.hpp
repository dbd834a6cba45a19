#pragma once
// A tag rendered exactly (area-sampled from 8x supersampling, so its true corners are known to
// well under 0.01 px), for the template fit's test and benchmark.
#include <array>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/tag_image.hpp"

namespace yolov8_test {

struct Scene {
  cv::Mat grey;
  std::array<cv::Point2d, 4> corners;  // true, tag order, OpenCV pixels
};

// The tag `id` of `family` with its square's corners at `corners` on a grey 0.55 background.
inline Scene render(const std::string& family, int id, const std::array<cv::Point2d, 4>& corners, cv::Size size = {160, 120}) {
  const yolotag::apriltag::TagImage tag = yolotag::apriltag::family_tag_image(family, id);
  constexpr int kCellPx = 32, kSuper = 8;
  cv::Mat src;
  cv::resize(tag.cells, src, cv::Size(), kCellPx, kCellPx, cv::INTER_NEAREST);
  // Cell coordinates (edges at integers) -> small-image pixels, through the square's corners.
  const float bs = static_cast<float>(tag.border_start), wb = static_cast<float>(tag.width_at_border);
  const cv::Point2f sq[4] = {{bs, bs}, {bs + wb, bs}, {bs + wb, bs + wb}, {bs, bs + wb}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i) dst[i] = cv::Point2f(static_cast<float>(corners[i].x), static_cast<float>(corners[i].y));
  const cv::Matx33d cells_to_small(cv::getPerspectiveTransform(sq, dst));
  // Source pixel s -> cell (s + 0.5) / kCellPx; small pixel x -> big kSuper x + (kSuper - 1) / 2.
  const cv::Matx33d src_to_cells(1.0 / kCellPx, 0, 0.5 / kCellPx, 0, 1.0 / kCellPx, 0.5 / kCellPx, 0, 0, 1);
  const cv::Matx33d small_to_big(kSuper, 0, (kSuper - 1) / 2.0, 0, kSuper, (kSuper - 1) / 2.0, 0, 0, 1);
  cv::Mat big;
  cv::warpPerspective(src, big, cv::Mat(small_to_big * cells_to_small * src_to_cells),
                      cv::Size(size.width * kSuper, size.height * kSuper), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                      cv::Scalar(140));
  Scene s;
  cv::resize(big, s.grey, size, 0, 0, cv::INTER_AREA);
  s.corners = corners;
  return s;
}

// Corners as the edge refinement leaves them on blurred markers: 2 % too large, 0.3 px off.
inline std::array<cv::Point2d, 4> as_refined(const std::array<cv::Point2d, 4>& c) {
  const cv::Point2d centre = (c[0] + c[1] + c[2] + c[3]) / 4.0;
  std::array<cv::Point2d, 4> out;
  for (std::size_t i = 0; i < 4; ++i) out[i] = centre + (c[i] - centre) * 1.02 + cv::Point2d(0.3, -0.2);
  return out;
}

inline void add_noise(cv::Mat* grey, double sigma, unsigned seed) {
  cv::Mat n(grey->size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, sigma);
  cv::Mat f;
  grey->convertTo(f, CV_32F);
  f += n;
  f.convertTo(*grey, CV_8U);
}

// A motion streak of `length` px at `deg` (centred, bilinear-splatted, unit sum), 15x15.
inline cv::Mat streak(double length, double deg) {
  cv::Mat k = cv::Mat::zeros(15, 15, CV_32F);
  const double a = deg * M_PI / 180;
  for (int i = 0; i <= 64; ++i) {
    const double t = (i / 64.0 - 0.5) * length, x = 7 + t * std::cos(a), y = 7 - t * std::sin(a);
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
    k.at<float>(y0, x0) += (1 - fx) * (1 - fy);
    k.at<float>(y0, x0 + 1) += fx * (1 - fy);
    k.at<float>(y0 + 1, x0) += (1 - fx) * fy;
    k.at<float>(y0 + 1, x0 + 1) += fx * fy;
  }
  return k / cv::sum(k)[0];
}

}  // namespace yolov8_test
