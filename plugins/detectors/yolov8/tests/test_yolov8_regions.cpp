// Full-resolution work in a marker's region: decoding its code (libapriltag on a crop) and
// refining its corners from the edges of the black square.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "corner_refine.hpp"
#include "frames.hpp"
#include "region_decoder.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yv = yolotag::yolov8;
using namespace yolov8_test;

namespace {

// Each pixel the mean of `grey_at` over S x S sub-pixel points (OpenCV pixel convention: pixel
// centres at integers), so that drawn edges sit exactly where the geometry says.
template <class GreyAt>
cv::Mat supersampled(cv::Size size, int S, GreyAt grey_at) {
  cv::Mat out(size, CV_8UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      double sum = 0;
      for (int sy = 0; sy < S; ++sy)
        for (int sx = 0; sx < S; ++sx) sum += grey_at(cv::Point2d(x - 0.5 + (sx + 0.5) / S, y - 0.5 + (sy + 0.5) / S));
      out.at<uchar>(y, x) = cv::saturate_cast<uchar>(sum / (S * S));
    }
  return out;
}

// A dark square on a light background, 8x8 points per pixel (corners clockwise on screen: TL,
// TR, BR, BL).
cv::Mat draw_square(const std::array<cv::Point2d, 4>& c, cv::Size size) {
  return supersampled(size, 8, [&](const cv::Point2d& p) {
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d e = c[(k + 1) % 4] - c[k], q = p - c[k];
      if (e.x * q.y - e.y * q.x < 0) return 210.0;  // left of an edge in image coordinates (y down): outside
    }
    return 30.0;
  });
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

// The family's tag `id` (its image, one cell of white paper around it) on a grey wall, its
// square's corners (TL, TR, BR, BL as the tag stands upright) at `quad`; 4x4 sub-pixel rays.
cv::Mat draw_tag(const std::string& family, int id, const std::array<cv::Point2d, 4>& quad, cv::Size size) {
  const yolotag::apriltag::TagImage t = yolotag::apriltag::family_tag_image(family, id);
  const float b = static_cast<float>(t.border_start), w = static_cast<float>(t.width_at_border);
  const cv::Point2f cells[4] = {{b, b}, {b + w, b}, {b + w, b + w}, {b, b + w}};
  cv::Point2f image[4];
  for (int i = 0; i < 4; ++i) image[i] = cv::Point2f(static_cast<float>(quad[i].x), static_cast<float>(quad[i].y));
  const cv::Matx33d to_cells(cv::getPerspectiveTransform(image, cells));
  return supersampled(size, 4, [&](const cv::Point2d& px) {
    const cv::Vec3d p = to_cells * cv::Vec3d(px.x, px.y, 1.0);
    const double u = p[0] / p[2], v = p[1] / p[2];
    const int cu = static_cast<int>(std::floor(u)), cv_ = static_cast<int>(std::floor(v));
    if (cu >= 0 && cv_ >= 0 && cu < t.total_width && cv_ < t.total_width) return t.cells.at<uchar>(cv_, cu) ? 220.0 : 25.0;
    if (u >= -1 && v >= -1 && u < t.total_width + 1 && v < t.total_width + 1) return 220.0;  // the paper around the tag
    return 110.0;                                                                              // the wall
  });
}

// The square's corners turned `deg` about `centre`, TL first, clockwise on screen.
std::array<cv::Point2d, 4> turned_square(const cv::Point2d& centre, double side, double deg) {
  const double a = deg * CV_PI / 180.0, r = side / std::sqrt(2.0);
  std::array<cv::Point2d, 4> quad;
  for (int k = 0; k < 4; ++k) {
    const double t = a - 3 * CV_PI / 4 + k * CV_PI / 2;
    quad[static_cast<std::size_t>(k)] = centre + cv::Point2d(r * std::cos(t), r * std::sin(t));
  }
  return quad;
}

int corners_outside(const std::array<cv::Point2d, 4>& c, cv::Size size) {
  int n = 0;
  for (const cv::Point2d& p : c) n += p.x < -0.5 || p.y < -0.5 || p.x > size.width - 0.5 || p.y > size.height - 0.5;
  return n;
}

TEST(Yolov8Refine, PlacesTheCornersOfATagCutByTheImageEdgeFromItsVisibleEdges) {
  // A marker entering the view: one corner outside the image (its two edges cut), the network's
  // guess 2 px off. Its lines, fitted to what is visible, place even the hidden corner.
  const cv::Size size(240, 200);
  for (const auto& [family, id] : std::vector<std::pair<std::string, int>>{{"tag36h11", 300}, {"tagStandard41h12", 1500}}) {
    const std::array<cv::Point2d, 4> truth = turned_square({190.5, 110.25}, 100, 25);
    ASSERT_EQ(corners_outside(truth, size), 1) << family;
    const cv::Mat grey = draw_tag(family, id, truth, size);
    const std::array<cv::Point2d, 4> guess = {truth[0] + cv::Point2d(1.5, -2), truth[1] + cv::Point2d(-2, 1.5),
                                              truth[2] + cv::Point2d(2, 2), truth[3] + cv::Point2d(-1.5, 2)};
    yv::RefineOptions o;
    o.inside_darker = yolotag::apriltag::family_tag_image(family, id).reversed_border ? -1 : 1;
    std::array<cv::Point2d, 4> c = guess;
    EXPECT_FALSE(yv::refine_corners(grey, &c, o)) << family << ": edges out of the image are refused by default";
    EXPECT_EQ(c, guess);
    o.allow_cut = true;
    ASSERT_TRUE(yv::refine_corners(grey, &c, o)) << family;
    for (int k = 0; k < 4; ++k)
      EXPECT_LT(std::hypot(c[k].x - truth[k].x, c[k].y - truth[k].y), 0.3) << family << " corner " << k;
  }
}

TEST(Yolov8Refine, RefusesACutEdgeTooShortToPlaceItsLine) {
  // Most of the marker beyond the left edge: its top and bottom edges show under 0.3 of their length.
  const cv::Size size(240, 200);
  const std::array<cv::Point2d, 4> truth = turned_square({-20.0, 100.0}, 100, 0);
  const cv::Mat grey = draw_tag("tag36h11", 300, truth, size);
  yv::RefineOptions o;
  o.inside_darker = 1;
  o.allow_cut = true;
  std::array<cv::Point2d, 4> c = truth;
  EXPECT_FALSE(yv::refine_corners(grey, &c, o));
  EXPECT_EQ(c, truth);
}

TEST(Yolov8Refine, TheWideSearchReachesCornersAnEighthOfTheSideOff) {
  // A 150-px marker whose guessed corners are turned 6 deg and shifted 11 px (12-16 px off, a
  // network's error on large tilted markers): beyond the fine search (at most 12 px), within the
  // wide one; the polarity keeps it on the square's edge, not the margin's or the code's.
  const cv::Size size(320, 280);
  for (const auto& [family, id] : std::vector<std::pair<std::string, int>>{{"tag36h11", 300}, {"tag25h9", 17},
                                                                          {"tagStandard41h12", 1500}}) {
    const std::array<cv::Point2d, 4> truth = turned_square({160.5, 140.25}, 150, 12);
    const cv::Mat grey = draw_tag(family, id, truth, size);
    const std::array<cv::Point2d, 4> guess = turned_square({169.5, 133.25}, 150, 18);
    ASSERT_GT(mean_corner_error(guess, truth), 12.0);
    yv::RefineOptions o;
    o.inside_darker = yolotag::apriltag::family_tag_image(family, id).reversed_border ? -1 : 1;
    std::array<cv::Point2d, 4> fine = guess;
    if (yv::refine_corners(grey, &fine, o)) {
      EXPECT_GT(mean_corner_error(fine, truth), 1.0) << family;
    }
    std::array<cv::Point2d, 4> wide = guess;
    ASSERT_TRUE(yv::refine_corners_wide(grey, &wide, o)) << family;
    EXPECT_LT(mean_corner_error(wide, truth), 0.2) << family;
  }
  const cv::Mat flat(280, 320, CV_8UC1, cv::Scalar(128));
  std::array<cv::Point2d, 4> c = turned_square({160, 140}, 150, 0);
  const auto before = c;
  yv::RefineOptions o;
  o.inside_darker = 1;
  EXPECT_FALSE(yv::refine_corners_wide(flat, &c, o));
  EXPECT_EQ(c, before);
}

TEST(Yolov8RegionDecoder, TheDefaultCropHoldsTheWholeCodeOfEveryLearnedFamily) {
  // The network's box is the box of the square's corners; tagStandard41h12's outer data ring lies
  // 0.2-0.4 of the square's side outside them, so its crop must reach further than tag36h11's.
  const std::vector<std::pair<std::string, int>> tags = {
      {"tag36h11", 300}, {"tag25h9", 17}, {"tag16h5", 5}, {"tagStandard41h12", 1500}};
  for (const auto& [family, id] : tags) {
    yv::RegionDecoder decoder(family, 1, 0.0);
    for (const double side : {24.0, 48.0, 90.0}) {
      // The square turned 20 deg about its centre, the box a little off as a network gives it.
      const std::array<cv::Point2d, 4> quad = turned_square({120.5, 100.25}, side, 20);
      const cv::Mat grey = draw_tag(family, id, quad, cv::Size(240, 200));
      cv::Rect2d box = box_of(quad);
      box.x += 0.05 * box.width;
      box.y -= 0.04 * box.height;
      const auto d = decoder.decode(grey, box, yv::RegionDecoder::default_margin(family), 40.0);
      ASSERT_TRUE(d.has_value()) << family << " side " << side;
      EXPECT_EQ(d->id, id) << family << " side " << side;
      double err = 0;  // each decoded corner to the nearest drawn one (the order is the decoder's)
      for (const cv::Point2d& p : d->corners) {
        double best = 1e9;
        for (const cv::Point2d& q : quad) best = std::min(best, std::hypot(p.x - q.x, p.y - q.y));
        err += best / 4;
      }
      EXPECT_LT(err, 0.5) << family << " side " << side;
    }
  }
  EXPECT_DOUBLE_EQ(yv::RegionDecoder::default_margin("tag36h11"), 0.3);
  EXPECT_DOUBLE_EQ(yv::RegionDecoder::default_margin("tagStandard41h12"), 0.575);
  EXPECT_THROW(yv::RegionDecoder::default_margin("tag99h1"), std::invalid_argument);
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
