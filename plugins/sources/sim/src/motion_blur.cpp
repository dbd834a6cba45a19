#include "motion_blur.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace yolotag::sim {
namespace {
constexpr int kTile = 16;
constexpr int kPad = 40;         // border added around the sharp image: reads never leave it
constexpr double kMaxHalf = 38;  // longest half blur, pixels
}  // namespace

Eigen::Vector2d exposure_motion(const CameraModel& lens, const RayTable& rays, const ExposurePoses& poses, int col,
                                int row, float depth) {
  const Eigen::Vector3d p_world = poses.mid * (rays.ray(col, row) * static_cast<double>(depth));
  cv::Point2d a, b;
  if (!lens.project(poses.start.inverse() * p_world, &a) || !lens.project(poses.end.inverse() * p_world, &b))
    return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(b.x - a.x, b.y - a.y);
}

void apply_motion_blur(const cv::Mat& sharp, const std::vector<float>& depth, const Renderer& renderer,
                       const ExposurePoses& poses, cv::Mat* out) {
  const CameraModel& lens = renderer.lens();
  const RayTable& rays = renderer.rays();
  const int w = sharp.cols, h = sharp.rows;
  cv::Mat padded;
  cv::copyMakeBorder(sharp, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  out->create(h, w, CV_8UC3);
  for (int ty = 0; ty < h; ty += kTile) {
    const int th = std::min(kTile, h - ty);
    for (int tx = 0; tx < w; tx += kTile) {
      const int tw = std::min(kTile, w - tx);
      const int cc = tx + tw / 2, cr = ty + th / 2;
      Eigen::Vector2d v = exposure_motion(lens, rays, poses, cc, cr, renderer.distance(poses.mid, cc, cr, depth));
      const double len = v.norm();
      if (len < 0.3) {
        for (int y = 0; y < th; ++y)
          std::copy_n(sharp.ptr<std::uint8_t>(ty + y) + 3 * tx, 3 * tw, out->ptr<std::uint8_t>(ty + y) + 3 * tx);
        continue;
      }
      if (len > 2 * kMaxHalf) v *= 2 * kMaxHalf / len;
      const int k_samples = std::min(static_cast<int>(std::ceil(std::min(len, 2 * kMaxHalf))) + 1, 80);
      // Fixed point: 8-bit bilinear weights, each sample's value (<= 255) summed in 16 bits.
      std::uint16_t acc[kTile * kTile * 3];
      const int n = 3 * tw;
      std::fill_n(acc, 3 * kTile * th, std::uint16_t{0});
      for (int k = 0; k < k_samples; ++k) {
        const double s = static_cast<double>(k) / (k_samples - 1) - 0.5;
        const double ox = s * v.x(), oy = s * v.y();
        const int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
        const int fx = static_cast<int>((ox - ix) * 256.0 + 0.5), fy = static_cast<int>((oy - iy) * 256.0 + 0.5);
        const std::uint16_t w00 = static_cast<std::uint16_t>((256 - fx) * (256 - fy) >> 8);
        const std::uint16_t w10 = static_cast<std::uint16_t>(fx * (256 - fy) >> 8);
        const std::uint16_t w01 = static_cast<std::uint16_t>((256 - fx) * fy >> 8);
        const std::uint16_t w11 = static_cast<std::uint16_t>(256 - w00 - w10 - w01);
        for (int y = 0; y < th; ++y) {
          const std::uint8_t* s0 = padded.ptr<std::uint8_t>(ty + y + iy + kPad) + 3 * (tx + ix + kPad);
          const std::uint8_t* s1 = s0 + padded.step[0];
          std::uint16_t* a = acc + 3 * kTile * y;
          int j = 0;
#if defined(__SSE2__)
          const __m128i zero = _mm_setzero_si128();
          const __m128i m00 = _mm_set1_epi16(static_cast<short>(w00)), m10 = _mm_set1_epi16(static_cast<short>(w10));
          const __m128i m01 = _mm_set1_epi16(static_cast<short>(w01)), m11 = _mm_set1_epi16(static_cast<short>(w11));
          for (; j + 8 <= n; j += 8) {
            auto load8 = [&](const std::uint8_t* p) {
              return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
            };
            __m128i sum = _mm_mullo_epi16(load8(s0 + j), m00);
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s0 + j + 3), m10));
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s1 + j), m01));
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s1 + j + 3), m11));
            __m128i* dst = reinterpret_cast<__m128i*>(a + j);
            _mm_storeu_si128(dst, _mm_add_epi16(_mm_loadu_si128(dst), _mm_srli_epi16(sum, 8)));
          }
#endif
          for (; j < n; ++j)
            a[j] = static_cast<std::uint16_t>(a[j] + ((w00 * s0[j] + w10 * s0[j + 3] + w01 * s1[j] + w11 * s1[j + 3]) >> 8));
        }
      }
      const std::uint32_t inv = (65536u + k_samples / 2) / k_samples;
      for (int y = 0; y < th; ++y) {
        std::uint8_t* o = out->ptr<std::uint8_t>(ty + y) + 3 * tx;
        const std::uint16_t* a = acc + 3 * kTile * y;
        for (int j = 0; j < n; ++j) o[j] = static_cast<std::uint8_t>(std::min<std::uint32_t>((a[j] * inv + 32768u) >> 16, 255u));
      }
    }
  }
}

}  // namespace yolotag::sim
