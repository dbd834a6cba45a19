#pragma once
// Deterministic randomness: every frame draws from a generator seeded by (seed, frame index),
// so a frame's image does not depend on which frames were rendered before it.

#include <cstdint>

namespace yolotag::sim {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t state_;
};

// A stream for one purpose of one frame: mixes seed, frame index and a purpose tag.
inline SplitMix64 frame_rng(std::uint64_t seed, std::uint64_t frame, std::uint64_t purpose) {
  SplitMix64 mix(seed * 0x9e3779b97f4a7c15ULL ^ (frame + 1) * 0xd1b54a32d192ed03ULL ^ purpose);
  return SplitMix64(mix.next());
}

}  // namespace yolotag::sim
