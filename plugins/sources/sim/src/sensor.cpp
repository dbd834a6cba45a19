#include "sensor.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "random.hpp"

namespace yolotag::sim {
namespace {
constexpr std::size_t kNoiseSize = std::size_t{1} << 22;
constexpr float kNoiseScale = 16.f;
}  // namespace

Sensor::Sensor(int width, int height, const SensorOptions& options)
    : options_(options), width_(width), height_(height) {
  vignette_.resize(static_cast<std::size_t>(width) * height, 1.f);
  if (options_.vignetting > 0.0) {
    // Natural vignetting: cos^4-like fall-off, scaled so the corners lose `vignetting`.
    const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1);
    const double r_corner2 = cx * cx + cy * cy;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const double r2 = ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / r_corner2;
        vignette_[static_cast<std::size_t>(y) * width + x] = static_cast<float>(1.0 - options_.vignetting * r2 * (1.0 - 0.3 * (1.0 - r2)));
      }
  }
  if (options_.read_noise > 0.0 || options_.shot_noise > 0.0) {
    noise_.resize(kNoiseSize);
    std::mt19937_64 rng(0x5e5a0123ULL);
    std::normal_distribution<float> g(0.f, 1.f);
    for (auto& n : noise_) n = static_cast<std::int8_t>(std::clamp(std::lround(g(rng) * kNoiseScale), -127L, 127L));
  }
  for (int i = 0; i < 256; ++i)
    sigma_lut_[i] = static_cast<float>(std::sqrt(options_.read_noise * options_.read_noise + options_.shot_noise * i) / kNoiseScale);
}

void Sensor::apply(cv::Mat* bgr, double gain, std::uint64_t noise_seed) const {
  if (options_.optics_blur_px > 0.0) cv::GaussianBlur(*bgr, *bgr, cv::Size(0, 0), options_.optics_blur_px);

  const bool noisy = !noise_.empty();
  const bool scaled = options_.vignetting > 0.0 || std::abs(gain - 1.0) > 1e-6;
  if (noisy || scaled) {
    SplitMix64 rng(noise_seed);
    const float g = static_cast<float>(gain);
    for (int y = 0; y < height_; ++y) {
      std::uint8_t* p = bgr->ptr<std::uint8_t>(y);
      const float* vig = vignette_.data() + static_cast<std::size_t>(y) * width_;
      if (!noisy) {
        for (int x = 0; x < width_; ++x) {
          const float k = vig[x] * g;
          for (int c = 0; c < 3; ++c) p[3 * x + c] = static_cast<std::uint8_t>(std::min(p[3 * x + c] * k + 0.5f, 255.f));
        }
        continue;
      }
      // One random offset per row into the noise table (rows do not repeat each other).
      const std::size_t n = 3 * static_cast<std::size_t>(width_);
      const std::int8_t* nz = noise_.data() + (rng.next() % (kNoiseSize - n));
      for (int x = 0; x < width_; ++x) {
        const float k = vig[x] * g;
        for (int c = 0; c < 3; ++c) {
          const float v = p[3 * x + c] * k;
          const int idx = std::min(static_cast<int>(v), 255);
          const float noisy_v = v + sigma_lut_[idx] * nz[3 * x + c];
          p[3 * x + c] = static_cast<std::uint8_t>(std::clamp(noisy_v + 0.5f, 0.f, 255.f));
        }
      }
    }
  }

  if (options_.jpeg_quality > 0) {
    std::vector<std::uint8_t> buf;
    if (!cv::imencode(".jpg", *bgr, buf, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality}))
      throw std::runtime_error("JPEG encoding failed");
    cv::imdecode(buf, cv::IMREAD_COLOR, bgr);
  }
}

}  // namespace yolotag::sim
