#pragma once
// The fixed rendered frames of tests/data/frames (sim source through yolov8-dataset; see
// tests/data/frames/README.md): images and their ground-truth markers.
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "yolotag/detection.hpp"

namespace yolov8_test {

struct GtMarker {
  int cls = -1;
  std::array<cv::Point2d, 4> corners{};
  bool all_visible = true;
};
struct TestFrame {
  std::string name;
  cv::Mat image;
  std::vector<GtMarker> markers;
};

inline std::string data_dir() { return std::string(YOLOTAG_SOURCE_DIR) + "/plugins/detectors/yolov8/tests/data/"; }

inline std::vector<TestFrame> load_frames(const std::string& prefix = "") {
  namespace fs = std::filesystem;
  std::vector<TestFrame> out;
  const fs::path dir = fs::path(data_dir()) / "frames" / "images" / "test";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".jpg" && e.path().filename().string().rfind(prefix, 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    TestFrame f;
    f.name = p.stem().string();
    f.image = cv::imread(p.string(), cv::IMREAD_COLOR);
    const fs::path lab = fs::path(data_dir()) / "frames" / "labels" / "test" / (f.name + ".txt");
    std::ifstream in(lab);
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ss(line);
      GtMarker m;
      double cx, cy, w, h;
      ss >> m.cls >> cx >> cy >> w >> h;
      for (int k = 0; k < 4; ++k) {
        double x, y, v;
        ss >> x >> y >> v;
        // Labels are normalised from the image's outer edge; OpenCV puts pixel centres at integers.
        m.corners[k] = cv::Point2d(x * f.image.cols - 0.5, y * f.image.rows - 0.5);
        m.all_visible = m.all_visible && v > 0;
      }
      f.markers.push_back(m);
    }
    out.push_back(std::move(f));
  }
  return out;
}

inline cv::Rect2d box_of(const std::array<cv::Point2d, 4>& c) {
  double x0 = c[0].x, y0 = c[0].y, x1 = x0, y1 = y0;
  for (const auto& p : c) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

inline double mean_corner_error(const std::array<cv::Point2d, 4>& a, const std::array<cv::Point2d, 4>& b) {
  double e = 0;
  for (int k = 0; k < 4; ++k) e += std::hypot(a[k].x - b[k].x, a[k].y - b[k].y);
  return e / 4;
}

}  // namespace yolov8_test
