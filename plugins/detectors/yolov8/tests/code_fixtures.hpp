#pragma once
// The grey crops of tests/data/code_decode (train/gen/make_decode_fixtures.py,
// make_soft_decode_fixtures.py) and their reference lines:
//   file family expected_id expected_rotation x1 y1 .. x4 y4 | the Python reference's result
// (reference.txt: the bit-by-bit read; soft_reference.txt: the soft-decision read).
#include <array>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "yolotag/apriltag/code_reader.hpp"

namespace yolov8_test {

inline std::string code_fixture_dir() {
  return std::string(YOLOTAG_SOURCE_DIR) + "/plugins/detectors/yolov8/tests/data/code_decode/";
}

struct CodeFixture {
  std::string file, family;
  int expected_id = -1, expected_rotation = -1;  // expected_id -1: must be rejected
  std::array<cv::Point2d, 4> corners{};          // as handed to the reader
  std::vector<double> reference;                 // the numbers after `|`
};

// Every line of `reference_file` in code_fixture_dir(); `reference_fields` numbers after `|`.
inline std::vector<CodeFixture> load_code_fixtures(const std::string& reference_file, std::size_t reference_fields) {
  std::ifstream in(code_fixture_dir() + reference_file);
  if (!in) ADD_FAILURE() << "cannot open " << code_fixture_dir() + reference_file;
  std::vector<CodeFixture> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    CodeFixture f;
    std::string bar;
    ss >> f.file >> f.family >> f.expected_id >> f.expected_rotation;
    for (auto& c : f.corners) ss >> c.x >> c.y;
    ss >> bar;
    f.reference.resize(reference_fields);
    for (double& v : f.reference) ss >> v;
    if (!ss || bar != "|") ADD_FAILURE() << reference_file << ": unreadable fixture line: " << line;
    out.push_back(f);
  }
  return out;
}

inline cv::Mat code_fixture_image(const CodeFixture& f) {
  cv::Mat g = cv::imread(code_fixture_dir() + f.file, cv::IMREAD_GRAYSCALE);
  if (g.empty()) ADD_FAILURE() << "cannot read " << code_fixture_dir() + f.file;
  return g;
}

// What the fixture itself expects of a reading (the reference could be wrong too).
inline void expect_as_fixture_says(const CodeFixture& f, const yolotag::apriltag::CodeReading& r) {
  if (f.expected_id >= 0) {
    EXPECT_TRUE(r.ok) << f.file;
    EXPECT_EQ(r.id, f.expected_id) << f.file;
    EXPECT_EQ(r.rotation, f.expected_rotation) << f.file;
  } else {
    EXPECT_FALSE(r.ok) << f.file << " (a wrong code must be rejected)";
    EXPECT_EQ(r.id, -1) << f.file;
  }
}

}  // namespace yolov8_test
