#include <cmath>

#include <gtest/gtest.h>

#include "yolotag/common/box.hpp"
#include "yolotag/common/csv.hpp"
#include "yolotag/common/input_error.hpp"
#include "yolotag/common/json.hpp"
#include "yolotag/common/stats.hpp"

using namespace yolotag::common;

TEST(Box, IouOfOverlappingAndDisjointBoxes) {
  const cv::Rect2d a(0, 0, 2, 2), b(1, 0, 2, 2), c(5, 5, 1, 1);
  EXPECT_DOUBLE_EQ(iou(a, b), 2.0 / 6.0);
  EXPECT_DOUBLE_EQ(iou(a, a), 1.0);
  EXPECT_DOUBLE_EQ(iou(a, c), 0.0);
  EXPECT_DOUBLE_EQ(iou(cv::Rect2d(), cv::Rect2d()), 0.0);
  EXPECT_FLOAT_EQ(iou(cv::Rect2f(0, 0, 2, 2), cv::Rect2f(1, 0, 2, 2)), 2.0f / 6.0f);
}

TEST(Box, BoxOfCornersInAnyOrder) {
  const cv::Rect2d box = box_of({cv::Point2d(3, 1), cv::Point2d(5, 2), cv::Point2d(4, 6), cv::Point2d(1, 4)});
  EXPECT_EQ(box, cv::Rect2d(1, 1, 4, 5));
}

TEST(Stats, MeanAndNearestRankPercentile) {
  EXPECT_TRUE(std::isnan(mean({})));
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  EXPECT_DOUBLE_EQ(mean({1, 2, 3, 6}), 3.0);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 2, 3}, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 2, 3}, 0.95), 5.0);
  EXPECT_DOUBLE_EQ(percentile({5, 1, 4, 2, 3}, 0.0), 1.0);
}

TEST(Csv, ColumnsByNameAndErrorsNamingTheLine) {
  const CsvTable t("# comment\na,b\n1,2\n3, 4\n", "x.csv");
  ASSERT_EQ(t.rows().size(), 2u);
  const auto cols = t.require({"b", "a"});
  EXPECT_DOUBLE_EQ(t.number(t.rows()[1], cols[0]), 4.0);
  EXPECT_FALSE(t.column("c"));
  try {
    (void)t.require({"a", "c", "d"});
    FAIL() << "missing columns accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c"), std::string::npos);
  }
  try {
    CsvTable bad("a,b\n1,2\n1\n", "bad.csv");
    FAIL() << "short row accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos);
  }
  EXPECT_FALSE(parse_finite("nan"));
  EXPECT_FALSE(parse_finite("1x"));
  EXPECT_EQ(*parse_finite("-2.5"), -2.5);
}

TEST(Json, NonFiniteNumbersBecomeNull) {
  Json j;
  j["a"] = number_or_null(1.5);
  j["b"] = number_or_null(NAN);
  j["s"] = "quote \" and\nnewline";
  EXPECT_EQ(j.dump(), "{\"a\":1.5,\"b\":null,\"s\":\"quote \\\" and\\nnewline\"}");
  EXPECT_THROW(read_text_file("/nonexistent/file.csv"), InputError);
}
