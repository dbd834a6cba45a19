#include "planar_image.hpp"

#include <opencv2/imgproc.hpp>

#include "bt601.hpp"

namespace yolotag::sim {
namespace {
int round_up(int v, int m) { return (v + m - 1) / m * m; }
}  // namespace

void PlanarImage::allocate(int width, int height, bool chroma) {
  luma_buf_.create(round_up(height, 16), round_up(width, 16), CV_8UC1);
  luma_ = luma_buf_(cv::Rect(0, 0, width, height));
  if (chroma) {
    const int cw = (width + 1) / 2, ch = (height + 1) / 2;
    for (int k = 0; k < 2; ++k) {
      chroma_buf_[k].create(round_up(ch, 8), round_up(cw, 8), CV_8UC1);
      chroma_[k] = chroma_buf_[k](cv::Rect(0, 0, cw, ch));
    }
  }
}

PlaneCoding PlanarImage::coding(int i) const {
  if (!limited_range_) return {0.f, 1.f, 0.f, 255.f};
  // BT.601 limited range: luma 16..235, chroma 128 +- 112.
  return i == 0 ? PlaneCoding{16.f, 219.f / 255.f, 16.f, 235.f} : PlaneCoding{128.f, 224.f / 255.f, 16.f, 240.f};
}

PlanarImage PlanarImage::grey_from_bgr(const cv::Mat& bgr) {
  PlanarImage p;
  p.allocate(bgr.cols, bgr.rows, false);
  cv::cvtColor(bgr, p.luma_, cv::COLOR_BGR2GRAY);
  return p;
}

PlanarImage PlanarImage::yuv420_from_bgr(const cv::Mat& bgr) {
  PlanarImage p;
  p.limited_range_ = true;
  p.allocate(bgr.cols, bgr.rows, true);
  if (bgr.cols % 2 == 0 && bgr.rows % 2 == 0) {
    bgr_to_yuv420(bgr, p.luma_, p.chroma_[0], p.chroma_[1]);  // straight into the planes
    return p;
  }
  // Odd sizes: the last row/column repeated; the even-sized luma fits the padded buffer.
  cv::Mat even;
  cv::copyMakeBorder(bgr, even, 0, bgr.rows % 2, 0, bgr.cols % 2, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  cv::Mat luma = p.luma_buf_(cv::Rect(0, 0, even.cols, even.rows));
  bgr_to_yuv420(even, luma, p.chroma_[0], p.chroma_[1]);
  return p;
}

PlanarImage PlanarImage::clone() const {
  PlanarImage p;
  p.limited_range_ = limited_range_;
  p.allocate(width(), height(), has_chroma());
  for (int i = 0; i < plane_count(); ++i) plane(i).copyTo(p.plane(i));
  return p;
}

cv::Mat PlanarImage::to_grey() const { return luma_.clone(); }

cv::Mat PlanarImage::to_bgr() const {
  if (!has_chroma()) {
    cv::Mat bgr;
    cv::cvtColor(luma_, bgr, cv::COLOR_GRAY2BGR);
    return bgr;
  }
  const int cw = chroma_[0].cols, ch = chroma_[0].rows, w = 2 * cw, h = 2 * ch;
  if (w == luma_.cols && h == luma_.rows) {
    cv::Mat bgr(h, w, CV_8UC3);
    yuv420_to_bgr(luma_, chroma_[0], chroma_[1], bgr);
    return bgr;
  }
  // Odd sizes: the last luma row/column repeated, the result cropped.
  cv::Mat luma;
  cv::copyMakeBorder(luma_, luma, 0, h - luma_.rows, 0, w - luma_.cols, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  cv::Mat bgr(h, w, CV_8UC3);
  yuv420_to_bgr(luma, chroma_[0], chroma_[1], bgr);
  return bgr(cv::Rect(0, 0, luma_.cols, luma_.rows)).clone();
}

}  // namespace yolotag::sim
