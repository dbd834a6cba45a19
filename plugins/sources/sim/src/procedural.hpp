#pragma once
// Procedural texture helpers: hashed value noise and its fractal sum. Cheap, deterministic,
// seedable; used once at configure time to bake the room's textures.

#include <cstdint>

namespace yolotag::sim {

// Smooth value noise in [0, 1] on the unit lattice.
float value_noise(float x, float y, std::uint32_t seed);
// Fractal sum of `octaves` value noises (each twice the frequency, half the amplitude),
// normalised to [0, 1]; `scale` is the size of the coarsest feature in input units.
float fbm(float x, float y, float scale, int octaves, std::uint32_t seed);
// Uniform hash of an integer lattice point in [0, 1).
float lattice_hash(int x, int y, std::uint32_t seed);

}  // namespace yolotag::sim
