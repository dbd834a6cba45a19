#pragma once
// The camera after the optics: exposure gain and vignetting, signal-dependent sensor noise,
// and compression artefacts (a JPEG round trip, standing in for the Bebop2's H.264 stream).
// The lens' point-spread function is applied by the renderer (see Renderer).
//
// It works on the planes of a PlanarImage. The noise parameters are per channel of the BGR
// image (independent per channel), so a plane gets the noise that its mix of channels has:
// luma 0.669 sigma, 4:2:0 chroma (a 2x2 mean of Cb or Cr) about 0.32 sigma. A grey frame
// therefore has the same statistics as the grey conversion of the colour frame.

#include <cstdint>
#include <vector>

#include "planar_image.hpp"

namespace yolotag::sim {

struct SensorOptions {
  double vignetting = 0.0;      // fractional darkening at the image corners
  double read_noise = 0.0;      // sigma of the signal-independent noise, grey levels per channel
  double shot_noise = 0.0;      // noise variance per grey level of signal (photon noise)
  int jpeg_quality = 0;         // 1..100; 0 = no compression
};

class Sensor {
 public:
  Sensor(int width, int height, const SensorOptions& options);
  // In place. gain: this frame's exposure multiplier. noise_seed picks this frame's noise
  // (deterministic). The image must have the size given to the constructor.
  void apply(PlanarImage* image, double gain, std::uint64_t noise_seed) const;
  const SensorOptions& options() const { return options_; }
  // Whether apply() would change an image at this gain.
  bool changes_image(double gain) const;

 private:
  struct Falloff {  // separable vignetting of one plane: gain = col[x] * row[y]
    std::vector<float> col, row;
  };
  SensorOptions options_;
  int width_, height_;
  Falloff luma_falloff_, chroma_falloff_;
  std::vector<std::int8_t> noise_;  // N(0, 1) * 16, drawn once; rows read it at random offsets
};

}  // namespace yolotag::sim
