// The sim's vectorised kernels give the results of their plain definitions, to the byte:
// the 2x upsampling equals cv::resize (INTER_LINEAR), the BT.601 conversions equal
// cv::cvtColor's I420 ones for every colour, and motion blur equals the mean of
// 8-bit bilinear taps along each tile's motion, whichever code path (AVX2, SSE2, scalar) the
// plane's tile widths and this CPU select.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bt601.hpp"
#include "cpu_features.hpp"
#include "motion_blur.hpp"
#include "upsample.hpp"

namespace ys = yolotag::sim;

namespace {

cv::Mat random_image(int w, int h, int type, std::uint64_t seed) {
  cv::Mat img(h, w, type);
  cv::RNG rng(seed);
  rng.fill(img, cv::RNG::UNIFORM, 0, 256);
  return img;
}

// blur_plane's definition, sample by sample: k = ceil(|v|) + 1 taps (at most 80) evenly spaced
// on [-v/2, v/2], each an 8-bit bilinear sample (weights rounded to 1/256, truncated to
// whole levels), their rounded mean; samples outside the plane repeat its edge.
cv::Mat reference_blur(const cv::Mat& sharp, const ys::MotionField& field, int subsampling) {
  const int ts = ys::MotionField::kTile / subsampling;
  cv::Mat out(sharp.size(), sharp.type());
  auto at = [&](int x, int y) {
    return static_cast<int>(sharp.at<std::uint8_t>(std::clamp(y, 0, sharp.rows - 1), std::clamp(x, 0, sharp.cols - 1)));
  };
  for (int y = 0; y < sharp.rows; ++y)
    for (int x = 0; x < sharp.cols; ++x) {
      const Eigen::Vector2d v = field.at(std::min(x / ts, field.cols - 1), std::min(y / ts, field.rows - 1)).cast<double>() /
                                static_cast<double>(subsampling);
      const double len = v.norm();
      EXPECT_LE(len, 76.5) << "the reference does not shorten motions";
      if (len < 0.3) {
        out.at<std::uint8_t>(y, x) = sharp.at<std::uint8_t>(y, x);
        continue;
      }
      const int k = std::min(static_cast<int>(std::ceil(len)) + 1, 80);
      std::uint32_t sum = 0;
      for (int q = 0; q < k; ++q) {
        const double s = static_cast<double>(q) / (k - 1) - 0.5;
        const double ox = s * v.x(), oy = s * v.y();
        const int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
        const int fx = static_cast<int>((ox - ix) * 256.0 + 0.5), fy = static_cast<int>((oy - iy) * 256.0 + 0.5);
        const int w0 = (256 - fx) * (256 - fy) >> 8, w1 = fx * (256 - fy) >> 8, w2 = (256 - fx) * fy >> 8;
        const int w3 = 256 - w0 - w1 - w2;
        const int px = x + ix, py = y + iy;
        sum += static_cast<std::uint32_t>(w0 * at(px, py) + w1 * at(px + 1, py) + w2 * at(px, py + 1) +
                                          w3 * at(px + 1, py + 1)) >> 8;
      }
      const std::uint32_t inv = (65536u + k / 2) / k;
      out.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::min<std::uint32_t>(((sum + k / 2) * inv) >> 16, 255u));
    }
  return out;
}

}  // namespace

TEST(FastKernels, UpsamplingByTwoEqualsOpenCvsBilinearResize) {
  int sizes[][2] = {{428, 240}, {1, 1}, {1, 6}, {7, 1}, {13, 9}, {2, 2}, {31, 17}};
  for (auto& s : sizes)
    for (int rep = 0; rep < 4; ++rep) {
      cv::Mat src = random_image(s[0], s[1], CV_8UC3, 17 * rep + s[0]);
      if (rep == 1) src.setTo(cv::Scalar(255, 255, 255));
      cv::Mat expected, got;
      cv::resize(src, expected, cv::Size(2 * s[0], 2 * s[1]), 0, 0, cv::INTER_LINEAR);
      ys::upsample_2x_bgr(src, &got);
      ASSERT_EQ(got.size(), expected.size());
      EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0) << s[0] << "x" << s[1] << " rep " << rep;
    }
  // A view into a larger image (rows not contiguous) reads only the view.
  cv::Mat big = random_image(50, 40, CV_8UC3, 5);
  cv::Mat view = big(cv::Rect(3, 2, 20, 11)), expected, got;
  cv::resize(view, expected, cv::Size(40, 22), 0, 0, cv::INTER_LINEAR);
  ys::upsample_2x_bgr(view, &got);
  EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0);
  cv::Mat grey(4, 4, CV_8UC1), out;
  EXPECT_THROW(ys::upsample_2x_bgr(grey, &out), std::invalid_argument);
}

TEST(FastKernels, MotionBlurEqualsTheMeanOfBilinearTapsOnEveryPath) {
  // A luma plane 16-sample tiles wide (with a last column of 8) and a chroma plane of 8-sample
  // tiles (with a last column of 4), rows that are not a multiple of 4, and motions from none
  // to the longest the motion field gives (76 px, 77 taps) in all directions.
  const int w = 104, h = 70;
  ys::MotionField field;
  field.cols = (w + 15) / 16;
  field.rows = (h + 15) / 16;
  cv::RNG rng(11);
  for (int k = 0; k < field.cols * field.rows; ++k) {
    const double len = k == 0 ? 0.1 : rng.uniform(0.0, 76.0), angle = rng.uniform(0.0, 2 * M_PI);
    field.motion.emplace_back(static_cast<float>(len * std::cos(angle)), static_cast<float>(len * std::sin(angle)));
  }
  for (int subsampling : {1, 2}) {
    const cv::Mat sharp = random_image(w / subsampling, h / subsampling + (subsampling == 2 ? 1 : 0), CV_8UC1, 3 + subsampling);
    cv::Mat got;
    ys::blur_plane(sharp, field, subsampling, &got);
    const cv::Mat expected = reference_blur(sharp, field, subsampling);
    cv::Mat diff;
    cv::compare(got, expected, diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0) << "subsampling " << subsampling;
  }
}

namespace {
// cv::cvtColor's I420 planes of an even-sized BGR image.
void opencv_i420(const cv::Mat& bgr, cv::Mat* y, cv::Mat* u, cv::Mat* v) {
  cv::Mat i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  const int w = bgr.cols, h = bgr.rows;
  *y = i420.rowRange(0, h).clone();
  *u = cv::Mat(h / 2, w / 2, CV_8UC1, i420.ptr(h)).clone();
  *v = cv::Mat(h / 2, w / 2, CV_8UC1, i420.ptr(h) + static_cast<std::size_t>(w / 2) * (h / 2)).clone();
}
}  // namespace

TEST(FastKernels, Bt601ToYuvEqualsOpenCvForEveryColour) {
  // Every BGR colour as the top-left pixel of a 2x2 block (whose chroma it gives), the
  // block's other pixels other colours: 8192 x 8192 pixels.
  const int w = 8192, h = 8192;
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint32_t block = static_cast<std::uint32_t>(y / 2) * (w / 2) + x / 2;
      const std::uint32_t c = (x % 2 == 0 && y % 2 == 0 ? block : block * 7 + 3 * (y % 2) + (x % 2)) & 0xffffffu;
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(c & 255, (c >> 8) & 255, c >> 16);
    }
  cv::Mat ey, eu, ev;
  opencv_i420(bgr, &ey, &eu, &ev);
  cv::Mat y(h, w, CV_8UC1), u(h / 2, w / 2, CV_8UC1), v(h / 2, w / 2, CV_8UC1);
  ys::bgr_to_yuv420(bgr, y, u, v);
  EXPECT_EQ(cv::norm(ey, y, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(eu, u, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(ev, v, cv::NORM_INF), 0.0);
}

TEST(FastKernels, Bt601ToBgrEqualsOpenCvForEveryYuv) {
  // Every (Cb, Cr) pair 64 times, its blocks' four pixels taking all 256 luma values.
  const int w = 4096, h = 4096;
  cv::Mat i420(h * 3 / 2, w, CV_8UC1);
  cv::Mat y = i420.rowRange(0, h);
  cv::Mat u(h / 2, w / 2, CV_8UC1, i420.ptr(h)), v(h / 2, w / 2, CV_8UC1, i420.ptr(h) + static_cast<std::size_t>(w / 2) * (h / 2));
  for (int j = 0; j < h / 2; ++j)
    for (int i = 0; i < w / 2; ++i) {
      const int c = j * (w / 2) + i, uv = c % 65536, block = (c / 65536) % 64;
      u.at<std::uint8_t>(j, i) = static_cast<std::uint8_t>(uv & 255);
      v.at<std::uint8_t>(j, i) = static_cast<std::uint8_t>(uv >> 8);
      for (int k = 0; k < 4; ++k) y.at<std::uint8_t>(2 * j + k / 2, 2 * i + k % 2) = static_cast<std::uint8_t>(4 * block + k);
    }
  cv::Mat expected, got(h, w, CV_8UC3);
  cv::cvtColor(i420, expected, cv::COLOR_YUV2BGR_I420);
  ys::yuv420_to_bgr(y, u, v, got);
  EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0);
}

TEST(FastKernels, Bt601ConversionsEqualOpenCvAtEveryWidth) {
  // Widths that leave vector tails of every length, and views into larger images.
  for (int w = 2; w <= 50; w += 2) {
    const cv::Mat big = random_image(w + 6, 10, CV_8UC3, w);
    const cv::Mat bgr = big(cv::Rect(3, 2, w, 6));
    cv::Mat ey, eu, ev;
    opencv_i420(bgr, &ey, &eu, &ev);
    cv::Mat y(6, w, CV_8UC1), u(3, w / 2, CV_8UC1), v(3, w / 2, CV_8UC1);
    ys::bgr_to_yuv420(bgr, y, u, v);
    EXPECT_EQ(cv::norm(ey, y, cv::NORM_INF) + cv::norm(eu, u, cv::NORM_INF) + cv::norm(ev, v, cv::NORM_INF), 0.0) << w;
    cv::Mat i420;
    cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
    cv::Mat expected, got(6, w, CV_8UC3);
    cv::cvtColor(i420, expected, cv::COLOR_YUV2BGR_I420);
    ys::yuv420_to_bgr(y, u, v, got);
    EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0) << w;
  }
  cv::Mat odd(5, 8, CV_8UC3), y(5, 8, CV_8UC1), u(2, 4, CV_8UC1), v(2, 4, CV_8UC1);
  EXPECT_THROW(ys::bgr_to_yuv420(odd, y, u, v), std::invalid_argument);
}

TEST(FastKernels, TheBaselineSwitchSelectsThePathsUnderTest) {
#if defined(YOLOTAG_SIM_HAVE_AVX2)
  const char* off = std::getenv("YOLOTAG_SIM_NO_AVX2");
  if (off && std::string(off) == "1") {
    EXPECT_FALSE(ys::cpu_has_avx2());
  } else {
    EXPECT_EQ(ys::cpu_has_avx2(), static_cast<bool>(__builtin_cpu_supports("avx2")));
  }
  std::printf("vector paths under test: %s\n", ys::cpu_has_avx2() ? "AVX2" : "baseline (SSE2, scalar)");
#else
  GTEST_SKIP() << "no x86-64 vector paths in this build";
#endif
}
