#include "motion_blur.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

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
  float acc[kTile * kTile * 3];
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
      std::fill_n(acc, 3 * kTile * th, 0.f);
      for (int k = 0; k < k_samples; ++k) {
        const double s = static_cast<double>(k) / (k_samples - 1) - 0.5;
        const double ox = s * v.x(), oy = s * v.y();
        const int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
        const float fx = static_cast<float>(ox - ix), fy = static_cast<float>(oy - iy);
        const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
        for (int y = 0; y < th; ++y) {
          const std::uint8_t* s0 = padded.ptr<std::uint8_t>(ty + y + iy + kPad) + 3 * (tx + ix + kPad);
          const std::uint8_t* s1 = s0 + padded.step[0];
          float* a = acc + 3 * kTile * y;
          for (int j = 0; j < 3 * tw; ++j) a[j] += w00 * s0[j] + w10 * s0[j + 3] + w01 * s1[j] + w11 * s1[j + 3];
        }
      }
      const float inv = 1.f / k_samples;
      for (int y = 0; y < th; ++y) {
        std::uint8_t* o = out->ptr<std::uint8_t>(ty + y) + 3 * tx;
        const float* a = acc + 3 * kTile * y;
        for (int j = 0; j < 3 * tw; ++j) o[j] = static_cast<std::uint8_t>(std::min(a[j] * inv + 0.5f, 255.f));
      }
    }
  }
}

}  // namespace yolotag::sim
