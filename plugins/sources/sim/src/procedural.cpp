#include "procedural.hpp"

#include <cmath>

namespace yolotag::sim {

float lattice_hash(int x, int y, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u ^
                    seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return (h >> 8) * (1.0f / 16777216.0f);
}

float value_noise(float x, float y, std::uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.f - 2.f * tx);  // smoothstep: no lattice creases
  ty = ty * ty * (3.f - 2.f * ty);
  const float a = lattice_hash(ix, iy, seed), b = lattice_hash(ix + 1, iy, seed);
  const float c = lattice_hash(ix, iy + 1, seed), d = lattice_hash(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

float fbm(float x, float y, float scale, int octaves, std::uint32_t seed) {
  float sum = 0.f, amp = 1.f, norm = 0.f, f = 1.f / scale;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise(x * f, y * f, seed + 977u * o);
    norm += amp;
    amp *= 0.5f;
    f *= 2.f;
  }
  return sum / norm;
}

}  // namespace yolotag::sim
