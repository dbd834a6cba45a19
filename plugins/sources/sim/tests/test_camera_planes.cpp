// The camera model after the optics works on YCbCr planes (PlanarImage): conversions keep the
// image, a grey frame has the noise of the grey conversion of a colour frame, the JPEG round
// trip is real lossy coding, and motion blur moves every plane by the same image motion.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "jpeg_round_trip.hpp"
#include "motion_blur.hpp"
#include "planar_image.hpp"
#include "sensor.hpp"

namespace ys = yolotag::sim;

namespace {

// Gentle gradients (at most 1/5 level per pixel), whatever the size.
cv::Mat smooth_bgr(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(60 + x / 8), static_cast<uchar>(80 + y / 5),
                                          static_cast<uchar>(200 - x / 7));
  return img;
}

double noise_sigma(const cv::Mat& grey_a, const cv::Mat& grey_b) {
  // Two noisy frames of the same flat scene: sigma = std(a - b) / sqrt(2).
  cv::Mat a, b, d;
  grey_a.convertTo(a, CV_32F);
  grey_b.convertTo(b, CV_32F);
  d = a - b;
  cv::Scalar mean, std;
  cv::meanStdDev(d, mean, std);
  return std[0] / std::sqrt(2.0);
}

}  // namespace

TEST(CameraPlanes, ColourRoundTripKeepsTheImageAtAnySize) {
  for (const cv::Size size : {cv::Size(856, 480), cv::Size(857, 481), cv::Size(33, 17)}) {
    const cv::Mat bgr = smooth_bgr(size.width, size.height);
    const ys::PlanarImage p = ys::PlanarImage::yuv420_from_bgr(bgr);
    EXPECT_EQ(p.plane(1).cols, (size.width + 1) / 2);
    EXPECT_EQ(p.plane(2).rows, (size.height + 1) / 2);
    const cv::Mat back = p.to_bgr();
    ASSERT_EQ(back.size(), size);
    EXPECT_LE(cv::norm(back, bgr, cv::NORM_INF), 4.0) << size;  // 4:2:0 of a smooth image, 8-bit
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::norm(ys::PlanarImage::grey_from_bgr(bgr).to_grey(), grey, cv::NORM_INF), 0.0);
  }
}

TEST(CameraPlanes, GreyFramesHaveTheNoiseOfTheGreyConversionOfColourFrames) {
  const cv::Mat flat(240, 320, CV_8UC3, cv::Scalar(120, 130, 140));
  ys::SensorOptions o;
  o.read_noise = 6.0;
  o.shot_noise = 0.1;
  const ys::Sensor sensor(flat.cols, flat.rows, o);
  auto frame = [&](bool colour, std::uint64_t seed) {
    ys::PlanarImage p = colour ? ys::PlanarImage::yuv420_from_bgr(flat) : ys::PlanarImage::grey_from_bgr(flat);
    sensor.apply(&p, 1.0, seed);
    cv::Mat grey;
    if (colour) {
      cv::cvtColor(p.to_bgr(), grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = p.to_grey();
    }
    return grey;
  };
  // Independent per-channel noise of variance read^2 + shot * 130, seen through the BT.601 weights.
  const double expected = 0.6686 * std::sqrt(6.0 * 6.0 + 0.1 * 130);
  const double grey_sigma = noise_sigma(frame(false, 1), frame(false, 2));
  const double colour_sigma = noise_sigma(frame(true, 1), frame(true, 2));
  EXPECT_NEAR(grey_sigma, expected, 0.08 * expected);
  EXPECT_NEAR(colour_sigma, expected, 0.15 * expected);
  // Deterministic per seed, different across seeds.
  EXPECT_EQ(cv::norm(frame(true, 5), frame(true, 5), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(frame(true, 5), frame(true, 6), cv::NORM_INF), 0.0);
}

TEST(CameraPlanes, GreyAndColourFramesClipAtBlackAlike) {
  // Near black the noise is clipped (a sensor has no values below black); limited-range luma
  // has codes below black, which the sensor must not use, or colour frames would come out
  // darker and noisier there than grey ones.
  const cv::Mat dark(240, 320, CV_8UC3, cv::Scalar(3, 3, 3));
  ys::SensorOptions o;
  o.read_noise = 6.0;
  const ys::Sensor sensor(dark.cols, dark.rows, o);
  ys::PlanarImage g = ys::PlanarImage::grey_from_bgr(dark), c = ys::PlanarImage::yuv420_from_bgr(dark);
  sensor.apply(&g, 1.0, 3);
  sensor.apply(&c, 1.0, 3);
  cv::Mat c_grey;
  cv::cvtColor(c.to_bgr(), c_grey, cv::COLOR_BGR2GRAY);
  const double mg = cv::mean(g.to_grey())[0], mc = cv::mean(c_grey)[0];
  EXPECT_GT(mg, 3.3);  // clipping at 0 lifts the mean of sigma-4 noise around 3 (to ~3.5)
  // The BGR conversion clips each channel again (luma plus chroma noise), lifting the colour
  // frame's dark mean a little more (measured: 3.57 grey, 4.20 colour).
  EXPECT_NEAR(mc, mg, 1.0);
  double lowest = 0;
  cv::minMaxLoc(c.plane(0), &lowest);
  EXPECT_GE(lowest, 16.0);  // no luma code below black
}

TEST(CameraPlanes, JpegRoundTripIsLossyCodingThatKeepsTheImage) {
  cv::Mat bgr = smooth_bgr(856, 480);
  cv::Mat noise(bgr.size(), CV_8UC3);
  cv::randu(noise, 0, 40);
  bgr += noise;  // detail the coder has to quantise
  for (const bool colour : {false, true}) {
    auto coded = [&](int quality) {
      ys::PlanarImage p = colour ? ys::PlanarImage::yuv420_from_bgr(bgr) : ys::PlanarImage::grey_from_bgr(bgr);
      const cv::Mat before = p.plane(0).clone();
      ys::jpeg_round_trip(&p, quality);
      return cv::norm(p.plane(0), before, cv::NORM_L2) / std::sqrt(static_cast<double>(before.total()));
    };
    const double q95 = coded(95), q30 = coded(30);
    EXPECT_GT(q95, 0.3) << "colour " << colour;  // lossy even at high quality
    EXPECT_LT(q95, 4.0) << "colour " << colour;
    EXPECT_GT(q30, 1.5 * q95) << "colour " << colour;  // lower quality, larger error
    EXPECT_LT(q30, 15.0) << "colour " << colour;
  }
}

TEST(CameraPlanes, MotionBlurSpreadsEveryPlaneByTheImageMotion) {
  // A white vertical bar on black, moving 12 px to the right during the exposure: the luma
  // bar widens by 12 px, the half-resolution chroma of a coloured bar by 6 samples.
  cv::Mat bgr(64, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.colRange(30, 34).setTo(cv::Scalar(40, 40, 240));
  ys::MotionField field;
  field.cols = 4;
  field.rows = 4;
  field.motion.assign(16, Eigen::Vector2f(12.f, 0.f));
  ys::PlanarImage p = ys::PlanarImage::yuv420_from_bgr(bgr);
  const cv::Mat luma_before = p.plane(0).clone(), cr_before = p.plane(2).clone();
  ys::apply_motion_blur(field, &p);
  auto width_above = [](const cv::Mat& plane, int row, int level) {
    int n = 0;
    for (int x = 0; x < plane.cols; ++x) n += plane.at<uchar>(row, x) > level;
    return n;
  };
  const int bg_y = luma_before.at<uchar>(32, 0), bg_cr = cr_before.at<uchar>(16, 0);
  EXPECT_EQ(width_above(luma_before, 32, bg_y + 2), 4);
  EXPECT_NEAR(width_above(p.plane(0), 32, bg_y + 2), 4 + 12, 2);
  EXPECT_NEAR(width_above(cr_before, 16, bg_cr + 2), 2, 1);
  EXPECT_NEAR(width_above(p.plane(2), 16, bg_cr + 2), 2 + 6, 2);
  // The mean along the row is kept (blur moves light, it does not make any).
  EXPECT_NEAR(cv::mean(p.plane(0).row(32))[0], cv::mean(luma_before.row(32))[0], 1.0);
}
