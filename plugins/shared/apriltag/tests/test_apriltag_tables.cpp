// The family table and tag images every user of libapriltag in the tree shares.
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/apriltag/corner_convention.hpp"
#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_image.hpp"

using namespace yolotag::apriltag;

TEST(Families, EveryListedFamilyCreatesAndSquareBorderIsASubset) {
  EXPECT_EQ(family_names().size(), 9u);
  for (const std::string& name : family_names()) {
    FamilyPtr f = create_family(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_GT(f->ncodes, 0u) << name;
  }
  for (const std::string& name : square_border_family_names()) {
    EXPECT_TRUE(has_square_border(name));
    EXPECT_NE(std::find(family_names().begin(), family_names().end(), name), family_names().end());
  }
  EXPECT_EQ(square_border_family_names().size(), 6u);
  EXPECT_FALSE(has_square_border("tagCircle21h7"));
  EXPECT_FALSE(has_square_border("tag99h99"));
}

TEST(Families, UnknownNameListsTheKnownOnes) {
  try {
    create_family("tag36h12");
    FAIL() << "unknown family accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tag36h11"), std::string::npos);
  }
}

TEST(Families, TheCodeReachesPastTheCornersByTheCellsOutsideTheSquare) {
  // tag36h11: 10 cells across, its square 8 (one white ring outside); tagStandard41h12: 9
  // across, its square 5 (a black ring and the outer data ring outside).
  EXPECT_DOUBLE_EQ(code_reach_beyond_corners("tag36h11"), 1.0 / 8);
  EXPECT_DOUBLE_EQ(code_reach_beyond_corners("tag25h9"), 1.0 / 7);
  EXPECT_DOUBLE_EQ(code_reach_beyond_corners("tag16h5"), 1.0 / 6);
  EXPECT_DOUBLE_EQ(code_reach_beyond_corners("tagStandard41h12"), 2.0 / 5);
  for (const std::string& name : family_names()) {
    const FamilyPtr f = create_family(name);
    EXPECT_DOUBLE_EQ(code_reach_beyond_corners(name) * 2 * f->width_at_border + f->width_at_border, f->total_width)
        << name;
  }
  EXPECT_THROW(code_reach_beyond_corners("tag36h12"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(code_reach_beyond_tag36h11("tag36h11"), 0.0);
  EXPECT_DOUBLE_EQ(code_reach_beyond_tag36h11("tagStandard41h12"), 2.0 / 5 - 1.0 / 8);
  EXPECT_DOUBLE_EQ(code_reach_beyond_tag36h11("tag36h10"), 0.0);
}

TEST(TagImage, SquareBorderFamiliesHaveTheirBlackSquareWhereTheImageSaysSo) {
  for (const std::string& name : square_border_family_names()) {
    const TagImage t = family_tag_image(name, 0);
    ASSERT_EQ(t.cells.rows, t.total_width) << name;
    const int b = t.border_start, w = t.width_at_border;
    // The border ring of the black square: black for normal, white for reversed borders.
    const int expect = t.reversed_border ? 255 : 0;
    for (int k = 0; k < w; ++k) {
      EXPECT_EQ(t.cells.at<unsigned char>(b, b + k), expect) << name;
      EXPECT_EQ(t.cells.at<unsigned char>(b + w - 1, b + k), expect) << name;
    }
  }
  EXPECT_THROW(family_tag_image("tag36h11", family_size("tag36h11")), std::invalid_argument);
  EXPECT_THROW(family_tag_image("tag36h11", -1), std::invalid_argument);
}

TEST(CornerConvention, FrameworkOrderPixelCentresAndCropMapping) {
  apriltag_detection_t det{};
  // libapriltag: BL, BR, TR, TL, pixel centres at +0.5.
  const double p[4][2] = {{10.5, 20.5}, {30.5, 20.5}, {30.5, 0.5}, {10.5, 0.5}};
  for (int i = 0; i < 4; ++i) det.p[i][0] = p[i][0], det.p[i][1] = p[i][1];
  const auto c = framework_corners(det);
  EXPECT_EQ(c[0], cv::Point2d(10, 0));   // TL
  EXPECT_EQ(c[1], cv::Point2d(30, 0));   // TR
  EXPECT_EQ(c[2], cv::Point2d(30, 20));  // BR
  EXPECT_EQ(c[3], cv::Point2d(10, 20));  // BL
  const auto s = framework_corners(det, 2.0, cv::Point2d(100, 50));
  EXPECT_DOUBLE_EQ(s[0].x, 100 + 10.5 / 2 - 0.5);
  EXPECT_DOUBLE_EQ(s[0].y, 50 + 0.5 / 2 - 0.5);
}

TEST(CodeReader, DefaultBitErrorsFollowTheChanceThatRandomBitsMatchACode) {
  // ncodes * 4 rotations * (codes within h bits) / 2^nbits, worked by hand
  EXPECT_NEAR(CodeReader::random_match_chance("tag16h5", 0), 30.0 * 4 / 65536, 1e-12);
  EXPECT_NEAR(CodeReader::random_match_chance("tag16h5", 1), 30.0 * 4 * 17 / 65536, 1e-12);
  EXPECT_NEAR(CodeReader::random_match_chance("tag16h5", 2), 30.0 * 4 * 137 / 65536, 1e-12);
  EXPECT_NEAR(CodeReader::random_match_chance("tag36h11", 2), 587.0 * 4 * 667 / 68719476736.0, 1e-15);
  EXPECT_EQ(CodeReader::default_max_hamming("tag16h5"), 1);
  EXPECT_EQ(CodeReader::default_max_hamming("tag25h9"), 2);
  EXPECT_EQ(CodeReader::default_max_hamming("tag36h11"), 2);
  EXPECT_EQ(CodeReader::default_max_hamming("tagStandard41h12"), 2);
  EXPECT_THROW(CodeReader::default_max_hamming("tagCircle21h7"), std::invalid_argument);
}

TEST(CodeReader, ReadingAgainstAFewIdsToleratesMoreBitErrors) {
  const CodeReader reader("tag36h11", 2);
  const std::vector<int> lab = {1, 2, 3, 4, 5, 6, 7, 8};
  const int h = reader.default_max_hamming_among(lab);
  std::printf("tag36h11 ids 1-8: %d bit errors\n", h);
  // tag36h11's codes are at least 11 bits apart (so at least 5 errors are never ambiguous), and
  // 8 codes x 4 rotations x sum_{i<=5} C(36, i) / 2^36 = 0.02 % of random patterns match within 5
  EXPECT_GE(h, 5);
  EXPECT_LE(h, 16);
  // One id: only the code's own turned copies bound the distance; the chance rule still holds.
  EXPECT_GE(reader.default_max_hamming_among({0}), 5);
  EXPECT_EQ(reader.default_max_hamming_among({}), 0);
  EXPECT_EQ(reader.default_max_hamming_among({100000}), 0);  // not of the family: ignored
}
