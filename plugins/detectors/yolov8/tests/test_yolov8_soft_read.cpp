// The soft-decision code read (CodeReader::read_soft) against its Python reference
// (train/gen/code_decode.py soft_decode) on the fixtures of tests/data/code_decode
// (soft_reference.txt, written by train/gen/make_soft_decode_fixtures.py): the crops of the bit
// read's test and blurred crops the bit read rejects through their true corners.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "code_fixtures.hpp"
#include "yolotag/apriltag/code_reader.hpp"

namespace ya = yolotag::apriltag;

namespace {

using Fixture = yolov8_test::CodeFixture;
using yolov8_test::expect_as_fixture_says;

// soft_reference.txt: after `|` ok, id, rotation, soft distance, gap of the Python reference.
std::vector<Fixture> load() { return yolov8_test::load_code_fixtures("soft_reference.txt", 5); }
cv::Mat image(const Fixture& f) { return yolov8_test::code_fixture_image(f); }

// The limits the reference used: the family's default, 0 / 0 where it has none (tag16h5).
ya::SoftLimits limits_of(const std::string& family) {
  return ya::CodeReader::default_soft_limits(family).value_or(ya::SoftLimits{0.0, 0.0});
}

bool blurred(const Fixture& f) { return f.file.rfind("motionblur_", 0) == 0 || f.file.rfind("defocus_", 0) == 0; }

TEST(SoftRead, AgreesWithThePythonReferenceOnEveryFixture) {
  const std::vector<Fixture> fx = load();
  ASSERT_EQ(fx.size(), 13u);
  for (const Fixture& f : fx) {
    const ya::CodeReader reader(f.family, 2);
    const ya::CodeReading r = reader.read_soft(image(f), f.corners, limits_of(f.family));
    EXPECT_EQ(r.ok, f.reference[0] == 1) << f.file;
    EXPECT_EQ(r.id, static_cast<int>(f.reference[1])) << f.file;
    EXPECT_EQ(r.rotation, static_cast<int>(f.reference[2])) << f.file;
    EXPECT_NEAR(r.soft_distance, f.reference[3], 1e-3) << f.file;
    EXPECT_NEAR(r.soft_gap, f.reference[4], 1e-3) << f.file;
    expect_as_fixture_says(f, r);
  }
}

TEST(SoftRead, ReadsBlurredCropsTheBitReadRejects) {
  int n = 0;
  for (const Fixture& f : load()) {
    if (!blurred(f)) continue;
    ++n;
    const ya::CodeReader reader(f.family, 2);
    const cv::Mat g = image(f);
    const ya::CodeReading bit = reader.read(g, f.corners);
    EXPECT_FALSE(bit.ok) << f.file << ": the bit read should reject it (Hamming " << bit.hamming << ")";
    EXPECT_GT(bit.hamming, 2) << f.file;
    const ya::CodeReading soft = reader.read_soft(g, f.corners, limits_of(f.family));
    EXPECT_TRUE(soft.ok) << f.file << " distance " << soft.soft_distance << " gap " << soft.soft_gap;
    EXPECT_EQ(soft.id, f.expected_id) << f.file;
    EXPECT_EQ(soft.rotation, 0) << f.file;
    // Blur costs distance: not a perfect read, but far nearer the right code than any other.
    EXPECT_GT(soft.soft_distance, 0.1) << f.file;
    EXPECT_GT(soft.soft_gap, 3.0) << f.file;
  }
  EXPECT_EQ(n, 3);
}

TEST(SoftRead, RejectsTheWrongCodeCornersOffTheMarkerAndInvertedContrast) {
  const std::vector<Fixture> fx = load();
  const ya::CodeReader reader("tag36h11", 2);
  const ya::SoftLimits lim = limits_of("tag36h11");
  for (const Fixture& f : fx) {
    if (f.family != "tag36h11") continue;
    const cv::Mat g = image(f);
    if (f.expected_id < 0) {
      // Its bits are clean and 7 from every code: the soft distance is the Hamming distance.
      const ya::CodeReading r = reader.read_soft(g, f.corners, lim);
      EXPECT_FALSE(r.ok);
      EXPECT_NEAR(r.soft_distance, 7.0, 0.05);
      continue;
    }
    std::array<cv::Point2d, 4> off = f.corners;
    const cv::Point2d shift = (f.corners[1] - f.corners[0]) * 0.25;  // two of the eight cells
    for (auto& c : off) c += shift;
    EXPECT_FALSE(reader.read_soft(g, off, lim).ok) << f.file << " read through corners two cells off";
    const cv::Mat inverted = 255 - g;
    const ya::CodeReading inv = reader.read_soft(inverted, f.corners, lim);
    EXPECT_FALSE(inv.ok) << f.file << " inverted";
    EXPECT_LT(inv.contrast, 0) << f.file;
  }
}

TEST(SoftRead, TheLimitsAreTheFamilysAndRefuseNonsense) {
  const std::optional<ya::SoftLimits> l36 = ya::CodeReader::default_soft_limits("tag36h11");
  ASSERT_TRUE(l36.has_value());
  EXPECT_DOUBLE_EQ(l36->max_distance, 2.5);
  EXPECT_DOUBLE_EQ(l36->min_gap, 2.0);
  EXPECT_TRUE(ya::CodeReader::default_soft_limits("tagStandard41h12").has_value());
  EXPECT_TRUE(ya::CodeReader::default_soft_limits("tag25h9").has_value());
  EXPECT_FALSE(ya::CodeReader::default_soft_limits("tag16h5").has_value());
  EXPECT_THROW(ya::CodeReader::default_soft_limits("tagCircle21h7"), std::invalid_argument);
  const Fixture f = load().front();
  const ya::CodeReader reader(f.family, 2);
  EXPECT_THROW(reader.read_soft(image(f), f.corners, ya::SoftLimits{-1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(reader.read_soft(image(f), f.corners, ya::SoftLimits{2.0, std::nan("")}), std::invalid_argument);
}

}  // namespace

namespace {

// The map's limits (the yolov8 detector's map_soft_max_distance / map_soft_min_gap defaults).
const ya::SoftLimits kMapLimits{6.0, 2.0};

std::vector<int> eight_ids_from(int first) {
  std::vector<int> ids;
  for (int i = 0; i < 8; ++i) ids.push_back(first + i);
  return ids;
}

TEST(SoftReadAmong, WithTheTrueIdAmongTheCandidatesReadsAsTheWholeCodeBookDoes) {
  int n = 0;
  for (const Fixture& f : load()) {
    if (f.expected_id < 0 || f.family == "tag16h5") continue;
    const ya::CodeReader reader(f.family, 2);
    const cv::Mat g = image(f);
    const ya::CodeReading whole = reader.read_soft(g, f.corners, limits_of(f.family));
    if (!whole.ok) continue;
    ++n;
    std::vector<int> ids = eight_ids_from(std::max(0, f.expected_id - 3));
    const ya::CodeReading among = reader.read_soft_among(g, f.corners, ids, kMapLimits);
    EXPECT_TRUE(among.ok) << f.file;
    EXPECT_EQ(among.id, whole.id) << f.file;
    EXPECT_EQ(among.rotation, whole.rotation) << f.file;
    EXPECT_NEAR(among.soft_distance, whole.soft_distance, 1e-9) << f.file;
    // Fewer codes compete: the next nearest is no nearer than in the whole book.
    EXPECT_GE(among.soft_gap, whole.soft_gap - 1e-9) << f.file;
  }
  EXPECT_GE(n, 8);
}

TEST(SoftReadAmong, AMarkerWhoseIdIsNotAmongThemIsNotReadAsOneOfThem) {
  int n = 0;
  for (const Fixture& f : load()) {
    if (f.expected_id < 0 || f.file.rfind("clean_", 0) != 0 || f.family == "tag16h5") continue;
    ++n;
    const ya::CodeReader reader(f.family, 2);
    // Eight ids next to the marker's but not it.
    const std::vector<int> ids = eight_ids_from(f.expected_id + 1);
    const ya::CodeReading r = reader.read_soft_among(image(f), f.corners, ids, kMapLimits);
    EXPECT_FALSE(r.ok) << f.file << " read as " << r.id;
    // Clean bits lie far from every other code (tag36h11's codes differ in 11 bits or more).
    EXPECT_GT(r.soft_distance, kMapLimits.max_distance) << f.file;
  }
  EXPECT_GE(n, 3);
}

TEST(SoftReadAmong, IdsOutsideTheFamilyAreIgnored) {
  const Fixture f = load().front();
  const ya::CodeReader reader(f.family, 2);
  const ya::CodeReading none = reader.read_soft_among(image(f), f.corners, {-1, 1000000}, kMapLimits);
  EXPECT_FALSE(none.ok);
  const ya::CodeReading with = reader.read_soft_among(image(f), f.corners, {-1, f.expected_id, 1000000}, kMapLimits);
  EXPECT_TRUE(with.ok);
  EXPECT_EQ(with.id, f.expected_id);
  EXPECT_THROW(reader.read_soft_among(image(f), f.corners, {f.expected_id}, ya::SoftLimits{-1.0, 2.0}),
               std::invalid_argument);
}

}  // namespace
