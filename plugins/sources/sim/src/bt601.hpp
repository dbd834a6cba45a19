#pragma once
// BGR <-> YCbCr 4:2:0 (BT.601, limited range) with OpenCV's fixed-point arithmetic
// (cv::COLOR_BGR2YUV_I420 and COLOR_YUV2BGR_I420, 20-bit coefficients), to the byte, on
// separate planes: the camera model's planes are converted in place instead of through an
// I420 buffer and copies, with AVX2 (checked at run time; without it, through OpenCV).
//
// As in OpenCV, a 2x2 block's chroma is that of its top-left pixel, and converting back
// gives all four pixels the block's chroma.

#include <opencv2/core/mat.hpp>

namespace yolotag::sim {

// bgr: CV_8UC3 of even width and height; y (bgr's size), cb and cr (half size each way):
// CV_8UC1 views to write.
void bgr_to_yuv420(const cv::Mat& bgr, cv::Mat& y, cv::Mat& cb, cv::Mat& cr);

// The inverse, into bgr (CV_8UC3 of y's size, even), which must be allocated.
void yuv420_to_bgr(const cv::Mat& y, const cv::Mat& cb, const cv::Mat& cr, cv::Mat& bgr);

}  // namespace yolotag::sim
