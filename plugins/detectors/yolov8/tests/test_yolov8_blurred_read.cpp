// The blurred read (apriltag::BlurredCodeReader, read_blurred_marker) on rendered markers blurred
// across their cells: it reads those the soft read rejects, with ids no training saw, through
// true and through corners a network would give; it refuses what is no marker of the family
// (another family's marker, a texture, a quad off the image) and bad limits.
#include <array>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "blurred_marker.hpp"
#include "rendered_tag.hpp"
#include "yolotag/apriltag/blurred_code_reader.hpp"
#include "yolotag/apriltag/code_reader.hpp"

namespace ya = yolotag::apriltag;
namespace yv = yolotag::yolov8;

namespace {

const std::vector<std::string> kFamilies = {"tag36h11", "tag25h9", "tagStandard41h12", "tag16h5"};

// A marker of `side` px, turned `deg` in its plane and foreshortened, centred in a 200x160 frame.
std::array<cv::Point2d, 4> quad(double side, double deg, double squash = 0.85) {
  const double a = deg * M_PI / 180, h = side / 2;
  const cv::Point2d c(100.3, 80.6);
  const cv::Point2d sq[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::array<cv::Point2d, 4> q;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d p(sq[i].x, sq[i].y * squash);
    q[static_cast<std::size_t>(i)] = c + cv::Point2d(std::cos(a) * p.x - std::sin(a) * p.y, std::sin(a) * p.x + std::cos(a) * p.y);
  }
  return q;
}

cv::Mat blurred(const yolov8_test::Scene& s, double sigma_px, double streak_px = 0, double streak_deg = 0) {
  cv::Mat g;
  cv::GaussianBlur(s.grey, g, cv::Size(), sigma_px, sigma_px, cv::BORDER_REPLICATE);
  if (streak_px > 0) cv::filter2D(g, g, -1, yolov8_test::streak(streak_px, streak_deg), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  yolov8_test::add_noise(&g, 2.0, 7);
  return g;
}

ya::BlurredLimits limits(const std::string& family) { return ya::BlurredCodeReader::default_limits(family).value(); }

double mean_corner_error(const std::array<cv::Point2d, 4>& a, const std::array<cv::Point2d, 4>& b) {
  double e = 0;
  for (std::size_t k = 0; k < 4; ++k) e += cv::norm(a[k] - b[k]) / 4;
  return e;
}

TEST(BlurredRead, ReadsMarkersBlurredAcrossTheirCellsThatTheSoftReadRejects) {
  // Ids far from the lab's (0-7); blur of 0.6-0.9 of a cell (Gaussian sigma), one with a motion
  // streak on top. Each is beyond the sampling reads (bit by bit and soft) through true corners.
  struct Case { std::string family; int id; double side, deg, sigma, streak; };
  const Case cases[] = {{"tag36h11", 301, 40, 17, 3.5, 0},  {"tag36h11", 586, 36, 200, 1.5, 10},
                        {"tag25h9", 33, 36, 95, 3.25, 0},   {"tagStandard41h12", 1777, 45, 300, 5.0, 0},
                        {"tag16h5", 29, 32, 45, 3.25, 0}};
  int soft_rejected = 0;
  for (const Case& c : cases) {
    const yolov8_test::Scene s = yolov8_test::render(c.family, c.id, quad(c.side, c.deg), {200, 160});
    const cv::Mat g = blurred(s, c.sigma, c.streak, 30);
    const ya::CodeReader code(c.family, ya::CodeReader::default_max_hamming(c.family));
    const auto soft_limits = ya::CodeReader::default_soft_limits(c.family);
    const bool soft_ok = code.read(g, s.corners).ok || (soft_limits && code.read_soft(g, s.corners, *soft_limits).ok);
    soft_rejected += !soft_ok;
    const ya::BlurredCodeReader reader(c.family, kFamilies);
    const ya::BlurredReading r = reader.read(g, s.corners, limits(c.family));
    EXPECT_TRUE(r.ok) << c.family << " " << c.id << ": log ratio " << r.log_ratio << " explained " << r.explained
                      << " refusal " << static_cast<int>(r.refusal);
    EXPECT_EQ(r.id, c.id) << c.family;
    EXPECT_EQ(r.rotation, 0) << c.family;
    EXPECT_GT(r.sigma_px, 0.5 * c.sigma) << c.family;
    EXPECT_FALSE(soft_ok) << c.family << " " << c.id << ": the case should be beyond the sampling reads";
  }
  EXPECT_EQ(soft_rejected, 5);
}

TEST(BlurredRead, ReadsAndMeasuresThroughCornersANetworkGives) {
  const std::array<cv::Point2d, 4> truth = quad(42, 128);
  const yolov8_test::Scene s = yolov8_test::render("tag36h11", 412, truth, {200, 160});
  const cv::Mat g = blurred(s, 2.4);
  // The network's corners: in the image's order (a quarter turn from the tag's), 1.5 px off.
  std::array<cv::Point2d, 4> net;
  const cv::Point2d off[4] = {{1.5, -0.8}, {-1.2, 1.1}, {0.9, 1.4}, {-1.4, -1.0}};
  for (std::size_t k = 0; k < 4; ++k) net[k] = truth[(k + 3) % 4] + off[k];
  const ya::BlurredCodeReader reader("tag36h11", kFamilies);
  const auto m = yv::read_blurred_marker(g, net, reader, limits("tag36h11"));
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->id, 412);
  EXPECT_LT(mean_corner_error(m->corners, truth), 0.5) << "fitted corners in the tag's order";
  EXPECT_GT(m->sigma_cells, 0.3);
}

TEST(BlurredRead, RefusesAnotherFamilysMarker) {
  for (const auto& [marker, reader_family] : std::vector<std::pair<std::string, std::string>>{
           {"tag25h9", "tag36h11"}, {"tag36h11", "tag25h9"}, {"tag36h11", "tag16h5"}, {"tagStandard41h12", "tag36h11"}}) {
    const yolov8_test::Scene s = yolov8_test::render(marker, 7, quad(44, 10), {200, 160});
    const cv::Mat g = blurred(s, 1.5);
    const ya::BlurredCodeReader reader(reader_family, kFamilies);
    const ya::BlurredReading r = reader.read(g, s.corners, limits(reader_family));
    EXPECT_FALSE(r.ok) << marker << " read as " << reader_family << " id " << r.id << " log ratio " << r.log_ratio
                       << " explained " << r.explained;
    EXPECT_NE(r.refusal, ya::BlurredRefusal::kNone);
    // Whatever the limits say, the marker's own family explains it better: the guard refuses
    // the nearest code of the wrong family.
    EXPECT_EQ(reader.guard(g, s.corners, reader.fit(g, s.corners), ya::BlurredGuards::kRivalsOnly),
              ya::BlurredRefusal::kRivalFitsBetter)
        << marker << " read as " << reader_family;
  }
}

TEST(BlurredRead, RefusesTexturesAndQuadsOffTheImage) {
  cv::Mat noise(160, 200, CV_8U);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(noise, noise, cv::Size(), 2.0);
  cv::Mat checker(160, 200, CV_8U);
  for (int y = 0; y < 160; ++y)
    for (int x = 0; x < 200; ++x) checker.at<std::uint8_t>(y, x) = ((x / 6 + y / 6) % 2) ? 220 : 30;
  for (const std::string& f : kFamilies) {
    const ya::BlurredCodeReader reader(f, kFamilies);
    for (const cv::Mat& g : {noise, checker}) {
      for (double deg : {0.0, 33.0}) {
        const ya::BlurredReading r = reader.read(g, quad(48, deg, 1.0), limits(f));
        EXPECT_FALSE(r.ok) << f << " id " << r.id << " log ratio " << r.log_ratio << " explained " << r.explained;
      }
    }
    std::array<cv::Point2d, 4> away = quad(40, 0);
    for (auto& p : away) p += cv::Point2d(1000, 0);
    const ya::BlurredReading r = reader.read(noise, away, limits(f));
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.refusal, ya::BlurredRefusal::kNoFit);
    EXPECT_EQ(r.id, -1);
    // Quads a network should never give, but a hostile model might: a self-crossing one, one
    // collapsed to a line, one with a corner at infinity. Refused, without a crash.
    const std::array<cv::Point2d, 4> crossing = {cv::Point2d(60, 60), cv::Point2d(140, 60), cv::Point2d(100, 60.5),
                                                 cv::Point2d(60, 100)};
    const std::array<cv::Point2d, 4> line = {cv::Point2d(60, 60), cv::Point2d(100, 60), cv::Point2d(140, 60),
                                             cv::Point2d(180, 60)};
    const std::array<cv::Point2d, 4> infinite = {cv::Point2d(60, 60), cv::Point2d(1e300, 60), cv::Point2d(140, 100),
                                                 cv::Point2d(60, 100)};
    for (const auto& q : {crossing, line, infinite}) EXPECT_FALSE(reader.read(noise, q, limits(f)).ok) << f;
    EXPECT_EQ(reader.fit(noise, line).id, -1) << f;
    EXPECT_EQ(reader.fit(noise, infinite).id, -1) << f;
  }
}

TEST(BlurredRead, RejectsBadLimitsAndBlurs) {
  const ya::BlurredCodeReader reader("tag36h11");
  const cv::Mat g(120, 160, CV_8U, cv::Scalar(128));
  EXPECT_THROW(reader.read(g, quad(40, 0), {-1.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(reader.read(g, quad(40, 0), {10.0, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(reader.fit_at(g, quad(40, 0), 0.0), std::invalid_argument);
  EXPECT_THROW(ya::BlurredCodeReader("tagCircle21h7"), std::invalid_argument);
  EXPECT_THROW(ya::BlurredCodeReader("tag36h11", {"tag36h11", "nosuchfamily"}), std::invalid_argument);
  for (const std::string& f : kFamilies) EXPECT_TRUE(ya::BlurredCodeReader::default_limits(f).has_value()) << f;
}

}  // namespace
