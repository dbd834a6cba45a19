#include "sensor.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "jpeg_round_trip.hpp"
#include "random.hpp"

namespace yolotag::sim {
namespace {
constexpr std::size_t kNoiseSize = std::size_t{1} << 22;
constexpr float kNoiseScale = 16.f;
// Noise sigma of a plane per unit of per-channel sigma: the norm of its BGR weights (BT.601),
// and for 4:2:0 chroma the 2x2 mean on top (half again).
constexpr float kLumaNoise = 0.6686f;   // |(0.299, 0.587, 0.114)|
constexpr float kChromaNoise = 0.32f;   // |Cb| = 0.623, |Cr| = 0.657, / 2

// Vignetting as a separable fall-off vx(x) * vy(y), each 1 - a u^2 with u in [-1, 1] across the
// image, so that the corners lose `vignetting`; separable keeps the per-sample work a multiply.
// Samples of a subsampled plane sit at the centre of the pixels they cover.
std::vector<float> falloff(int n_samples, int subsampling, int image_size, double a) {
  std::vector<float> g(n_samples);
  const double half = 0.5 * (image_size - 1);
  for (int i = 0; i < n_samples; ++i) {
    const double x = subsampling * i + 0.5 * (subsampling - 1);
    const double u = std::clamp((x - half) / half, -1.0, 1.0);
    g[i] = static_cast<float>(1.0 - a * u * u);
  }
  return g;
}
struct NoiseModel {
  const std::int8_t* table;  // nullptr: no noise
  float read2, shot;
};

// One plane row: code -> signal, times gain and fall-off, plus noise whose variance follows
// the signal (photon + read noise), back to code. `light` is the luma row the shot noise
// depends on, every kLightStep-th sample (the row itself for luma).
template <int kLightStep>
void process_row(std::uint8_t* p, int n, const float* col, float ky, PlaneCoding c, float noise_k,
                 const std::uint8_t* light, PlaneCoding light_c, const NoiseModel& noise, SplitMix64* rng) {
  if (!noise.table) {
    for (int i = 0; i < n; ++i) {
      const float v = c.offset + (p[i] - c.offset) * (col[i] * ky);
      p[i] = static_cast<std::uint8_t>(std::min(std::max(v, c.lo), c.hi) + 0.5f);
    }
    return;
  }
  // One random offset per row into the noise table (rows do not repeat each other).
  const std::int8_t* nz = noise.table + (rng->next() % (kNoiseSize - static_cast<std::size_t>(n)));
  const float amp = noise_k * c.scale / kNoiseScale;
  const float inv_light = 1.f / light_c.scale;
  for (int i = 0; i < n; ++i) {
    const float k = col[i] * ky;
    const float signal = std::max((light[i * kLightStep] - light_c.offset) * inv_light * k, 0.f);
    const float v = c.offset + (p[i] - c.offset) * k + std::sqrt(noise.read2 + noise.shot * signal) * (nz[i] * amp);
    // Clipped at black and white in the signal's terms, so that grey and colour frames clip
    // alike (the limited-range luma has room below black that a sensor does not).
    p[i] = static_cast<std::uint8_t>(std::min(std::max(v, c.lo), c.hi) + 0.5f);
  }
}
}  // namespace

Sensor::Sensor(int width, int height, const SensorOptions& options) : options_(options), width_(width), height_(height) {
  const double a = 1.0 - std::sqrt(1.0 - std::clamp(options_.vignetting, 0.0, 0.99));
  luma_falloff_ = {falloff(width, 1, width, a), falloff(height, 1, height, a)};
  chroma_falloff_ = {falloff((width + 1) / 2, 2, width, a), falloff((height + 1) / 2, 2, height, a)};
  if (options_.read_noise > 0.0 || options_.shot_noise > 0.0) {
    noise_.resize(kNoiseSize);
    std::mt19937_64 rng(0x5e5a0123ULL);
    std::normal_distribution<float> g(0.f, 1.f);
    for (auto& n : noise_) n = static_cast<std::int8_t>(std::clamp(std::lround(g(rng) * kNoiseScale), -127L, 127L));
  }
}

bool Sensor::changes_image(double gain) const {
  return !noise_.empty() || options_.vignetting > 0.0 || std::abs(gain - 1.0) > 1e-6 || options_.jpeg_quality > 0;
}

void Sensor::apply(PlanarImage* image, double gain, std::uint64_t noise_seed) const {
  const bool noisy = !noise_.empty();
  const bool scaled = options_.vignetting > 0.0 || std::abs(gain - 1.0) > 1e-6;
  if (noisy || scaled) {
    // Luma and chroma draw from their own streams: a grey frame's luma noise is the colour
    // frame's, whatever the chroma does.
    SplitMix64 rng(noise_seed), chroma_rng(noise_seed ^ 0xc4c4c4c4c4c4c4c4ULL);
    const NoiseModel noise{noisy ? noise_.data() : nullptr, static_cast<float>(options_.read_noise * options_.read_noise),
                           static_cast<float>(options_.shot_noise)};
    cv::Mat& luma = image->plane(0);
    const PlaneCoding lc = image->coding(0);
    const float g = static_cast<float>(gain);
    auto luma_row = [&](int y) {
      std::uint8_t* p = luma.ptr<std::uint8_t>(y);
      process_row<1>(p, luma.cols, luma_falloff_.col.data(), g * luma_falloff_.row[y], lc, kLumaNoise, p, lc, noise, &rng);
    };
    if (!image->has_chroma()) {
      for (int y = 0; y < luma.rows; ++y) luma_row(y);
    } else {
      // Chroma row j first (its shot noise reads the luma of rows 2j before they change),
      // then luma rows 2j and 2j + 1.
      for (int j = 0; j < image->plane(1).rows; ++j) {
        const std::uint8_t* light = luma.ptr<std::uint8_t>(2 * j);
        for (int k = 1; k <= 2; ++k) {
          cv::Mat& ch = image->plane(k);
          process_row<2>(ch.ptr<std::uint8_t>(j), ch.cols, chroma_falloff_.col.data(), g * chroma_falloff_.row[j],
                         image->coding(k), kChromaNoise, light, lc, noise, &chroma_rng);
        }
        for (int y = 2 * j; y < std::min(2 * j + 2, luma.rows); ++y) luma_row(y);
      }
    }
  }
  if (options_.jpeg_quality > 0) jpeg_round_trip(image, options_.jpeg_quality);
}

}  // namespace yolotag::sim
