#include "yolotag/yolo_format/labels.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace yolotag::yolo {

std::optional<std::string> pose_label(const Detection& d, int class_index, int width, int height,
                                      double min_side) {
  // Ultralytics coordinates: pixel edges at integers, so shift OpenCV's centres by +0.5.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& c : d.corners) {
    x0 = std::min(x0, c.x + 0.5), x1 = std::max(x1, c.x + 0.5);
    y0 = std::min(y0, c.y + 0.5), y1 = std::max(y1, c.y + 0.5);
  }
  x0 = std::clamp(x0, 0.0, static_cast<double>(width));
  x1 = std::clamp(x1, 0.0, static_cast<double>(width));
  y0 = std::clamp(y0, 0.0, static_cast<double>(height));
  y1 = std::clamp(y1, 0.0, static_cast<double>(height));
  if (x1 - x0 <= 0.0 || y1 - y0 <= 0.0 || x1 - x0 < min_side || y1 - y0 < min_side) return std::nullopt;
  char buf[64];
  std::string line = std::to_string(class_index);
  auto add = [&](double v) {
    std::snprintf(buf, sizeof buf, " %.6f", v);
    line += buf;
  };
  add(0.5 * (x0 + x1) / width);
  add(0.5 * (y0 + y1) / height);
  add((x1 - x0) / width);
  add((y1 - y0) / height);
  for (const auto& c : d.corners) {
    const double x = c.x + 0.5, y = c.y + 0.5;
    const bool inside = x >= 0.0 && y >= 0.0 && x <= width && y <= height;
    add(inside ? x / width : 0.0);
    add(inside ? y / height : 0.0);
    line += inside ? " 2" : " 0";
  }
  return line;
}

PoseLabel parse_pose_label(const std::string& line) {
  std::istringstream in(line);
  PoseLabel l;
  if (!(in >> l.class_index >> l.cx >> l.cy >> l.w >> l.h)) throw std::invalid_argument("bad label line: " + line);
  for (int k = 0; k < 4; ++k)
    if (!(in >> l.kx[k] >> l.ky[k] >> l.kv[k])) throw std::invalid_argument("bad keypoints in label line: " + line);
  std::string extra;
  if (in >> extra) throw std::invalid_argument("extra fields in label line: " + line);
  return l;
}

const char* split_name(Split s) {
  switch (s) {
    case Split::kTrain: return "train";
    case Split::kVal: return "val";
    case Split::kTest: return "test";
  }
  return "train";
}

Split split_of(std::uint64_t seq, std::uint64_t block, std::uint64_t seed, const std::array<double, 3>& fractions) {
  std::uint64_t z = (seq / std::max<std::uint64_t>(block, 1)) * 0x9e3779b97f4a7c15ULL + seed * 0xd1b54a32d192ed03ULL + 1;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  const double u = (z >> 11) * 0x1.0p-53;
  if (u < fractions[0]) return Split::kTrain;
  if (u < fractions[0] + fractions[1]) return Split::kVal;
  return Split::kTest;
}

}  // namespace yolotag::yolo
