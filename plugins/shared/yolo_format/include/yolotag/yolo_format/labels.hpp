#pragma once
// The ultralytics pose label format and the dataset split rule: the one label writer of the
// tree (the yolo_dataset sink, the yolov8-dataset tool, their tests).
//
// One line per marker: `class cx cy w h x0 y0 v0 x1 y1 v1 x2 y2 v2 x3 y3 v3`, every coordinate
// normalised by the image size with ultralytics' convention (the image spans [0, 1], pixel
// edges at integers), so x_norm = (x_opencv + 0.5) / width. Keypoints are the marker corners
// in the framework's order (TL, TR, BR, BL); v = 2 for a corner inside the image, 0 (and
// coordinates 0 0) for one outside it. The box is the corners' bounding box clipped to the
// image; a marker whose clipped box is narrower or lower than `min_side` pixels (or has no
// area) gets no label.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "yolotag/detection.hpp"

namespace yolotag::yolo {

// The label line of one marker, or nullopt when its box inside the image has no area or a
// side under `min_side` px.
std::optional<std::string> pose_label(const Detection& marker, int class_index, int width, int height,
                                      double min_side = 0.0);

// Parsed form of a label line (for tests and tools).
struct PoseLabel {
  int class_index = -1;
  double cx = 0, cy = 0, w = 0, h = 0;
  std::array<double, 4> kx{}, ky{};
  std::array<int, 4> kv{};
};
// Throws std::invalid_argument on a malformed line.
PoseLabel parse_pose_label(const std::string& line);

enum class Split { kTrain = 0, kVal = 1, kTest = 2 };
const char* split_name(Split s);

// Frames go to splits in blocks of `block` consecutive sequence numbers (near-identical
// neighbouring frames never straddle two splits); a block's split is drawn from a hash of
// (seed, block index) with the given fractions (train, val, test; summing to 1).
Split split_of(std::uint64_t seq, std::uint64_t block, std::uint64_t seed, const std::array<double, 3>& fractions);

}  // namespace yolotag::yolo
