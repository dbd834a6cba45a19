#pragma once
// From network outputs to candidate markers: letterboxing, the raw-head decode (DFL
// expectation over the box distribution, anchor grid, sigmoid, keypoints), ultralytics'
// decoded layouts, and class-aware NMS. Pure functions, no OpenCV DNN: unit-tested against a
// reference computed by the training code.

#include <array>
#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "model_spec.hpp"

namespace yolotag::yolov8 {

// How a w0 x h0 image sits in the network input: scaled by `scale`, then offset by
// (left, top). The same rule as train/data.py (centred, padding split evenly).
struct Letterbox {
  double scale = 1.0;
  int left = 0, top = 0;
  int width = 0, height = 0;       // network input
  int inner_width = 0, inner_height = 0;  // the scaled image inside it
};
Letterbox letterbox_params(int w0, int h0, int width, int height);
// The network's input image (BGR, CV_8UC3): resized (INTER_AREA when shrinking) and padded.
cv::Mat letterbox(const cv::Mat& bgr, const Letterbox& lb, int pad_value);
// That image as the network's input tensor: float [1, 3, H, W], channels in the image's (BGR)
// order, values / 255. Bit for bit what cv::dnn::blobFromImage(image, 1 / 255.) gives, in a
// fifth of its time (1.66 against 0.28 ms at 448x256: it converts and scales the whole image
// first, then copies it out channel by channel).
cv::Mat input_blob(const cv::Mat& bgr);

struct Candidate {
  cv::Rect2f box;   // x, y, w, h
  int cls = -1;
  float score = 0.f;
  bool has_kpts = false;
  std::array<cv::Point2f, 4> kpts{};  // TL, TR, BR, BL
  std::array<float, 4> kvis{};        // visibility probability
};

// Raw head outputs in the order (box, cls[, kpt]) per level of `spec.strides`; each NCHW
// float with N = 1. Candidates with best class score > `conf`, in input pixels.
std::vector<Candidate> decode_raw(const std::vector<cv::Mat>& outputs, const ModelSpec& spec, float conf);

// Ultralytics' decoded layout: one float tensor [1, 4 + nc + 3*nkpt, N] (boxes cx cy w h,
// class scores after sigmoid, keypoints x y visibility). Also accepts [1, N, C] (transposed).
std::vector<Candidate> decode_ultralytics(const cv::Mat& output, int nc, int nkpt, float conf);

// Greedy NMS in score order; class-aware keeps overlapping boxes of different classes.
std::vector<Candidate> nms(std::vector<Candidate> candidates, float iou_threshold, bool class_aware,
                           std::size_t max_detections);

// From network-input pixels (pixel-edge coordinates, as trained) to original-image pixels
// (OpenCV convention: pixel centres at integers).
void to_image(Candidate* c, const Letterbox& lb);

}  // namespace yolotag::yolov8
