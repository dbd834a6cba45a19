#pragma once
// Bilinear upsampling by exactly two each way, for the room raster cast at half resolution.
//
// Equal to the byte to cv::resize(INTER_LINEAR) at scale 2 (OpenCV's fixed-point bilinear
// path: weights 1/4 and 3/4, one rounding at the end), which it replaces because OpenCV's
// general resampler spends most of a sim frame's upsampling time on bookkeeping the exact
// factor two does not need. Samples outside the source repeat its edge, as cv::resize does.

#include <opencv2/core/mat.hpp>

namespace yolotag::sim {

// src: CV_8UC3 (any size >= 1x1); dst: (re)allocated to 2 src.rows x 2 src.cols, CV_8UC3.
void upsample_2x_bgr(const cv::Mat& src, cv::Mat* dst);

}  // namespace yolotag::sim
