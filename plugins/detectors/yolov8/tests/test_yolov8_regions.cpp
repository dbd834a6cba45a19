// Full-resolution work in a marker's region: decoding its code (libapriltag on a crop) and
// refining its corners from the edges of the black square.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "corner_refine.hpp"
#include "frames.hpp"
#include "region_decoder.hpp"

namespace yv = yolotag::yolov8;
using namespace yolov8_test;

namespace {

// A dark square on a light background, point-sampled 8x8 per pixel and averaged, so that its
// edges sit exactly where the corners say (OpenCV pixel convention; corners clockwise on
// screen: TL, TR, BR, BL).
cv::Mat draw_square(const std::array<cv::Point2d, 4>& c, cv::Size size) {
  const int S = 8;
  cv::Mat out(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      int inside = 0;
      for (int sy = 0; sy < S; ++sy)
        for (int sx = 0; sx < S; ++sx) {
          const cv::Point2d p(x - 0.5 + (sx + 0.5) / S, y - 0.5 + (sy + 0.5) / S);
          bool in = true;
          for (int k = 0; k < 4 && in; ++k) {
            const cv::Point2d e = c[(k + 1) % 4] - c[k], q = p - c[k];
            in = e.x * q.y - e.y * q.x >= 0;  // right of each edge in image coordinates (y down)
          }
          inside += in;
        }
      out.at<uchar>(y, x) = cv::saturate_cast<uchar>(210.0 - 180.0 * inside / (S * S));
    }
  return out;
}

TEST(Yolov8Refine, RecoversTheEdgesOfATiltedSquareToATenthOfAPixel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1.5, 1.5);
  for (int trial = 0; trial < 5; ++trial) {
    const double a = 0.1 + 0.25 * trial, s = 12 + 6 * trial;  // rotation, half size (stays in the image)
    const cv::Point2d c0(80.3 + trial, 61.7);
    std::array<cv::Point2d, 4> truth;
    const cv::Point2d dirs[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // TL TR BR BL
    for (int k = 0; k < 4; ++k)
      truth[k] = c0 + cv::Point2d(s * (dirs[k].x * std::cos(a) - dirs[k].y * std::sin(a)),
                                  s * (dirs[k].x * std::sin(a) + dirs[k].y * std::cos(a)));
    const cv::Mat img = draw_square(truth, cv::Size(170, 130));
    std::array<cv::Point2d, 4> guess = truth;
    for (auto& p : guess) {
      // y first: the order gcc gave the two draws as one call's arguments (C++ leaves it open).
      const double dy = jitter(rng);
      const double dx = jitter(rng);
      p += cv::Point2d(dx, dy);
    }
    ASSERT_GT(mean_corner_error(guess, truth), 0.5);
    ASSERT_TRUE(yv::refine_corners(img, &guess)) << trial;
    EXPECT_LT(mean_corner_error(guess, truth), 0.1) << trial;
  }
}

TEST(Yolov8Refine, LeavesCornersAloneWhereThereIsNoEdge) {
  const cv::Mat flat(100, 100, CV_8UC1, cv::Scalar(128));
  std::array<cv::Point2d, 4> c = {cv::Point2d(30, 30), {70, 30}, {70, 70}, {30, 70}};
  const auto before = c;
  EXPECT_FALSE(yv::refine_corners(flat, &c));
  EXPECT_EQ(c, before);
}

TEST(Yolov8RegionDecoder, DecodesEveryFullyVisibleMarkerOfAPaperFrameInItsBox) {
  const auto frames = load_frames("paper_");
  ASSERT_FALSE(frames.empty());
  yv::RegionDecoder decoder("tag36h11", 1, 0.0);
  int decoded = 0, tried = 0;
  for (const TestFrame& f : frames) {
    cv::Mat grey;
    cv::cvtColor(f.image, grey, cv::COLOR_BGR2GRAY);
    for (const GtMarker& m : f.markers) {
      if (!m.all_visible) continue;
      ++tried;
      // A box as a network would give it: the marker's box, a little off.
      cv::Rect2d box = box_of(m.corners);
      box.x += 0.1 * box.width;
      box.y -= 0.08 * box.height;
      const auto d = decoder.decode(grey, box, 0.3, 40.0);
      if (!d) continue;
      ++decoded;
      EXPECT_EQ(d->id, m.cls + 1) << f.name;
      EXPECT_LT(mean_corner_error(d->corners, m.corners), 0.6) << f.name << " marker " << m.cls + 1;
    }
  }
  EXPECT_GT(tried, 10);
  EXPECT_EQ(decoded, tried);
}

TEST(Yolov8RegionDecoder, FindsNothingWhereThereIsNoMarker) {
  const auto frames = load_frames("clean_");
  ASSERT_FALSE(frames.empty());
  cv::Mat grey;
  cv::cvtColor(frames[0].image, grey, cv::COLOR_BGR2GRAY);
  yv::RegionDecoder decoder("tag36h11", 1, 0.0);
  EXPECT_FALSE(decoder.decode(grey, cv::Rect2d(400, 20, 40, 40), 0.3, 40.0));  // ceiling, no marker
  EXPECT_THROW(yv::RegionDecoder("tag99h1", 1, 0.0), std::invalid_argument);
}

}  // namespace
