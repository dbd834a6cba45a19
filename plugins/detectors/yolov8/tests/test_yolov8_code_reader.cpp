// The homography code decode (yolotag/apriltag/code_reader.hpp) against its Python reference
// (train/gen/code_decode.py) on the fixtures of tests/data/code_decode: clean and blurred
// crops of the four learned families, a small marker, corners handed a quarter turn off, and
// a wrong-code crop that must be rejected.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "code_fixtures.hpp"
#include "yolotag/apriltag/code_reader.hpp"

namespace ya = yolotag::apriltag;

namespace {

using Fixture = yolov8_test::CodeFixture;
using yolov8_test::expect_as_fixture_says;

// reference.txt: after `|` ok, id, rotation, Hamming distance of the Python reference.
std::vector<Fixture> load() { return yolov8_test::load_code_fixtures("reference.txt", 4); }
cv::Mat image(const Fixture& f) { return yolov8_test::code_fixture_image(f); }

TEST(CodeReader, AgreesWithThePythonReferenceOnEveryFixture) {
  const std::vector<Fixture> fx = load();
  ASSERT_EQ(fx.size(), 10u);
  for (const Fixture& f : fx) {
    const ya::CodeReader reader(f.family, 2);
    const ya::CodeReading r = reader.read(image(f), f.corners);
    EXPECT_EQ(r.ok, f.reference[0] == 1) << f.file;
    EXPECT_EQ(r.id, static_cast<int>(f.reference[1])) << f.file;
    EXPECT_EQ(r.rotation, static_cast<int>(f.reference[2])) << f.file;
    EXPECT_EQ(r.hamming, static_cast<int>(f.reference[3])) << f.file;
    expect_as_fixture_says(f, r);
  }
}

TEST(CodeReader, FindsTheRotationWhateverCornerComesFirst) {
  for (const Fixture& f : load()) {
    if (f.expected_id < 0) continue;
    const cv::Mat g = image(f);
    const ya::CodeReader reader(f.family, 2);
    // The tag's own corners, then every cyclic start: the id stays, the rotation follows.
    const auto truth = ya::CodeReader::tag_corners(f.corners, f.expected_rotation);
    for (int roll = 0; roll < 4; ++roll) {
      std::array<cv::Point2d, 4> given;
      for (int i = 0; i < 4; ++i) given[static_cast<std::size_t>(i)] = truth[static_cast<std::size_t>((i + roll) % 4)];
      const ya::CodeReading r = reader.read(g, given);
      ASSERT_TRUE(r.ok) << f.file << " roll " << roll;
      EXPECT_EQ(r.id, f.expected_id) << f.file << " roll " << roll;
      EXPECT_EQ(r.rotation, (4 - roll) % 4) << f.file << " roll " << roll;
      const auto back = ya::CodeReader::tag_corners(given, r.rotation);
      for (int i = 0; i < 4; ++i) EXPECT_EQ(back[static_cast<std::size_t>(i)], truth[static_cast<std::size_t>(i)]);
    }
  }
}

TEST(CodeReader, RejectsCornersThatMissTheMarkerAndInvertedContrast) {
  const Fixture f = load().front();  // clean_36h11_7
  const cv::Mat g = image(f);
  const ya::CodeReader reader(f.family, 2);
  std::array<cv::Point2d, 4> off = f.corners;
  for (auto& c : off) c += cv::Point2d(9, 7);  // a third of the marker off
  EXPECT_FALSE(reader.read(g, off).ok);
  cv::Mat inverted = 255 - g;
  const ya::CodeReading r = reader.read(inverted, f.corners);
  EXPECT_FALSE(r.ok);
  EXPECT_LT(r.contrast, 0);
}

TEST(CodeReader, RefusesFamiliesItCannotRead) {
  EXPECT_THROW(ya::CodeReader("tagCircle21h7", 2), std::invalid_argument);
  EXPECT_THROW(ya::CodeReader("tag99h1", 2), std::invalid_argument);
  EXPECT_THROW(ya::CodeReader("tag36h11", 4), std::invalid_argument);
}

}  // namespace

TEST(CodeReader, ReadingAgainstTheMapsIdsAcceptsMoreErrorsOnlyForThoseIds) {
  const std::vector<Fixture> fx = load();
  const auto find = [&](const std::string& file) {
    for (const Fixture& f : fx)
      if (f.file == file) return f;
    ADD_FAILURE() << "no fixture " << file;
    return Fixture{};
  };
  const ya::CodeReader reader("tag36h11", 2);
  // A clean marker of id 7: read among a map that has it, not among one that has not, even
  // with 5 bit errors allowed (tag36h11's codes are at least 11 bits apart).
  const Fixture clean = find("clean_36h11_7.png");
  const ya::CodeReading in_map = reader.read_among(image(clean), clean.corners, {3, 7, 9}, 5);
  EXPECT_TRUE(in_map.ok);
  EXPECT_EQ(in_map.id, 7);
  EXPECT_EQ(in_map.rotation, 0);
  EXPECT_EQ(in_map.hamming, 0);
  EXPECT_FALSE(reader.read_among(image(clean), clean.corners, {1, 2, 3}, 5).ok);
  // The wrong code lies 7 or more bits from every code: with a map of its nearest code's id it is
  // rejected with 6 errors allowed and read as that id with 7.
  const Fixture wrong = find("wrong_code_36h11.png");
  EXPECT_FALSE(reader.read(image(wrong), wrong.corners).ok);
  std::vector<int> every(587);
  for (int i = 0; i < 587; ++i) every[static_cast<std::size_t>(i)] = i;
  const ya::CodeReading nearest = reader.read_among(image(wrong), wrong.corners, every, 16);
  ASSERT_TRUE(nearest.ok);
  EXPECT_EQ(nearest.hamming, 7);
  EXPECT_FALSE(reader.read_among(image(wrong), wrong.corners, {nearest.id}, 6).ok);
  const ya::CodeReading seven = reader.read_among(image(wrong), wrong.corners, {nearest.id}, 7);
  EXPECT_TRUE(seven.ok);
  EXPECT_EQ(seven.id, nearest.id);
  EXPECT_EQ(seven.hamming, 7);
  EXPECT_FALSE(reader.read_among(image(clean), clean.corners, {}, 16).ok);  // no candidates
  EXPECT_THROW(reader.read_among(image(clean), clean.corners, {7}, 17), std::invalid_argument);
}
