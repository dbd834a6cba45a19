#pragma once
// Full-resolution decoding of one marker the network found: libapriltag runs on a crop around
// the network's box (upscaled when the marker is small) and the decoded tag that overlaps the
// box best gives the marker's id and its corners. This is the hybrid design's second half:
// the network finds markers at reduced resolution, the decoder reads their codes at full.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace yolotag::yolov8 {

struct DecodedMarker {
  int id = -1;
  std::array<cv::Point2d, 4> corners{};  // framework order and pixel convention, full image
  double decision_margin = 0.0;
  int hamming = 0;
};

class RegionDecoder {
 public:
  // Throws std::invalid_argument for a family libapriltag does not ship.
  RegionDecoder(const std::string& family, int max_hamming, double min_decision_margin);
  ~RegionDecoder();
  RegionDecoder(const RegionDecoder&) = delete;
  RegionDecoder& operator=(const RegionDecoder&) = delete;

  // `grey`: the full CV_8UC1 image; `box`: the network's box in it. The crop is the box grown
  // by `margin` of its size on every side (at least 4 px), upscaled so that its shorter box
  // side is at least `min_side_px`. nullopt when nothing decodes there.
  std::optional<DecodedMarker> decode(const cv::Mat& grey, const cv::Rect2d& box, double margin,
                                      double min_side_px) const;

  static const std::vector<std::string>& families();

  // The crop margin when a pipeline gives none: tag36h11's 0.3, grown by how much further the
  // family's code reaches past its corners (apriltag::code_reach_beyond_tag36h11): tag25h9 0.32,
  // tag16h5 0.34, tagStandard41h12 0.575, whose outer data ring a 0.3 crop cuts through (its
  // bit centres lie 0.3 of the square's side outside it). Throws like the constructor.
  static double default_margin(const std::string& family);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace yolotag::yolov8
