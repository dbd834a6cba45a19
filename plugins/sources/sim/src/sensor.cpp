#include "sensor.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "random.hpp"

namespace yolotag::sim {
namespace {
constexpr std::size_t kNoiseSize = std::size_t{1} << 22;
constexpr float kNoiseScale = 16.f;
}  // namespace

Sensor::Sensor(int width, int height, const SensorOptions& options)
    : options_(options), width_(width), height_(height) {
  // Vignetting as a separable fall-off vx(x) * vy(y), each 1 - a u^2 with u in [-1, 1], so
  // that the corners lose `vignetting`; separable keeps the per-pixel work a multiply.
  const double a = 1.0 - std::sqrt(1.0 - std::clamp(options_.vignetting, 0.0, 0.99));
  col_gain_.resize(3 * static_cast<std::size_t>(width));
  row_gain_.resize(height);
  for (int x = 0; x < width; ++x) {
    const double u = (x - 0.5 * (width - 1)) / (0.5 * (width - 1));
    for (int c = 0; c < 3; ++c) col_gain_[3 * x + c] = static_cast<float>(1.0 - a * u * u);
  }
  for (int y = 0; y < height; ++y) {
    const double v = (y - 0.5 * (height - 1)) / (0.5 * (height - 1));
    row_gain_[y] = static_cast<float>(1.0 - a * v * v);
  }
  if (options_.read_noise > 0.0 || options_.shot_noise > 0.0) {
    noise_.resize(kNoiseSize);
    std::mt19937_64 rng(0x5e5a0123ULL);
    std::normal_distribution<float> g(0.f, 1.f);
    for (auto& n : noise_) n = static_cast<std::int8_t>(std::clamp(std::lround(g(rng) * kNoiseScale), -127L, 127L));
  }
}

void Sensor::apply(cv::Mat* bgr, double gain, std::uint64_t noise_seed) const {
  const bool noisy = !noise_.empty();
  const bool scaled = options_.vignetting > 0.0 || std::abs(gain - 1.0) > 1e-6;
  if (noisy || scaled) {
    SplitMix64 rng(noise_seed);
    const std::size_t n = 3 * static_cast<std::size_t>(width_);
    const float read2 = static_cast<float>(options_.read_noise * options_.read_noise);
    const float shot = static_cast<float>(options_.shot_noise);
    const float* col = col_gain_.data();
    for (int y = 0; y < height_; ++y) {
      std::uint8_t* p = bgr->ptr<std::uint8_t>(y);
      const float ky = static_cast<float>(gain) * row_gain_[y];
      if (!noisy) {
        for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(std::min(p[i] * (col[i] * ky) + 0.5f, 255.f));
        continue;
      }
      // One random offset per row into the noise table (rows do not repeat each other).
      // Noise sigma follows the signal: sqrt(read^2 + shot * value) (photon + read noise).
      const std::int8_t* nz = noise_.data() + (rng.next() % (kNoiseSize - n));
      for (std::size_t i = 0; i < n; ++i) {
        const float v = p[i] * (col[i] * ky);
        const float noisy_v = v + std::sqrt(read2 + shot * v) * (nz[i] * (1.f / kNoiseScale));
        p[i] = static_cast<std::uint8_t>(std::min(std::max(noisy_v + 0.5f, 0.f), 255.f));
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
