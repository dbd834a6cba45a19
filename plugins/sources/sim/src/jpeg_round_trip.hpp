#pragma once
// Compression artefacts: the planes are JPEG-coded at a quality and decoded again, in place,
// with libjpeg's raw-data interface (the planes go in and come out as they are: no colour
// conversion or resampling inside the codec) and its fast integer DCT.

#include "planar_image.hpp"

namespace yolotag::sim {

// quality 1..100. Throws std::runtime_error when the codec fails.
void jpeg_round_trip(PlanarImage* image, int quality);

}  // namespace yolotag::sim
