#pragma once
// The camera after the optics: exposure gain and vignetting, signal-dependent sensor noise,
// and compression artefacts (JPEG round trip, standing in for the Bebop2's H.264 stream).
// The lens' point-spread function is applied by the renderer (see Renderer).

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace yolotag::sim {

struct SensorOptions {
  double vignetting = 0.0;      // fractional darkening at the image corners
  double read_noise = 0.0;      // sigma of the signal-independent noise, grey levels
  double shot_noise = 0.0;      // noise variance per grey level of signal (photon noise)
  int jpeg_quality = 0;         // 1..100; 0 = no compression
};

class Sensor {
 public:
  Sensor(int width, int height, const SensorOptions& options);
  // In place on a CV_8UC3 image. gain: this frame's exposure multiplier. noise_seed picks
  // this frame's noise (deterministic).
  void apply(cv::Mat* bgr, double gain, std::uint64_t noise_seed) const;
  const SensorOptions& options() const { return options_; }

 private:
  SensorOptions options_;
  int width_, height_;
  std::vector<float> col_gain_;     // vignetting per column, repeated for the 3 channels
  std::vector<float> row_gain_;     // vignetting per row
  std::vector<std::int8_t> noise_;  // N(0, 1) * 16, drawn once; frames read it at random offsets
};

}  // namespace yolotag::sim
