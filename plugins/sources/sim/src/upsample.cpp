#include "upsample.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace yolotag::sim {
namespace {
// One source row doubled along x, in quarters (3 * nearer + farther neighbour, <= 1020), as
// two planes of 3 * width samples: `even` the left output pixel of each source pixel (its
// farther neighbour is the left one), `odd` the right. Edge pixels are their own neighbours.
// Contiguous loops over a copy of the row with one pixel repeated at each end, so that they
// vectorise.
void widen_row(const std::uint8_t* src, int width, std::uint8_t* padded, std::uint16_t* even, std::uint16_t* odd) {
  const int n = 3 * width;
  std::memcpy(padded, src, 3);
  std::memcpy(padded + 3, src, static_cast<std::size_t>(n));
  std::memcpy(padded + 3 + n, src + n - 3, 3);
  const std::uint8_t* mid = padded + 3;
  for (int p = 0; p < n; ++p) even[p] = static_cast<std::uint16_t>(3 * mid[p] + padded[p]);
  for (int p = 0; p < n; ++p) odd[p] = static_cast<std::uint16_t>(3 * mid[p] + mid[p + 3]);
}

// Output samples from the nearer and the farther widened source row. OpenCV's rounding: each
// row's contribution truncated to quarters first, then the sum rounded.
void blend_rows(const std::uint16_t* nearer, const std::uint16_t* farther, int n, std::uint8_t* out) {
  for (int k = 0; k < n; ++k)
    out[k] = static_cast<std::uint8_t>((((3 * nearer[k]) >> 2) + (farther[k] >> 2) + 2) >> 2);
}

// dst pixels 2i and 2i + 1 <- even and odd pixel i (3 bytes each), one 8-byte store per pair
// whose two spare bytes the next pair overwrites (the last pair is copied exactly).
void interleave(const std::uint8_t* even, const std::uint8_t* odd, int width, std::uint8_t* dst) {
  int i = 0;
  for (; i + 1 < width; ++i) {
    std::uint32_t e, o;
    std::memcpy(&e, even + 3 * i, 4);
    std::memcpy(&o, odd + 3 * i, 4);
    const std::uint64_t pair = (e & 0xffffffu) | (static_cast<std::uint64_t>(o & 0xffffffu) << 24);
    std::memcpy(dst + 6 * i, &pair, 8);
  }
  std::memcpy(dst + 6 * i, even + 3 * i, 3);
  std::memcpy(dst + 6 * i + 3, odd + 3 * i, 3);
}
}  // namespace

void upsample_2x_bgr(const cv::Mat& src, cv::Mat* dst) {
  if (src.type() != CV_8UC3 || src.empty()) throw std::invalid_argument("upsample_2x_bgr needs a non-empty CV_8UC3 image");
  const int w = src.cols, h = src.rows, n = 3 * w;
  dst->create(2 * h, 2 * w, CV_8UC3);
  // Widened rows j - 1, j, j + 1 (clamped to the image), each an even and an odd plane,
  // rotated as j advances; blended output rows before interleaving (4 spare bytes each).
  std::vector<std::uint16_t> widened(6 * static_cast<std::size_t>(n));
  std::vector<std::uint8_t> scratch(static_cast<std::size_t>(n) + 6 + 2 * (static_cast<std::size_t>(n) + 4));
  std::uint8_t* padded = scratch.data();
  std::uint8_t* out_even = padded + n + 6;
  std::uint8_t* out_odd = out_even + n + 4;
  struct Widened {
    std::uint16_t *even, *odd;
  } rows[3];
  for (int r = 0; r < 3; ++r) rows[r] = {widened.data() + 2 * r * n, widened.data() + (2 * r + 1) * n};
  auto widen = [&](int j, const Widened& into) { widen_row(src.ptr<std::uint8_t>(j), w, padded, into.even, into.odd); };
  widen(0, rows[0]);
  widen(0, rows[1]);
  widen(std::min(1, h - 1), rows[2]);
  for (int j = 0; j < h; ++j) {
    for (int side = 0; side < 2; ++side) {  // output rows 2j (farther row above) and 2j + 1 (below)
      const Widened& farther = rows[side == 0 ? 0 : 2];
      blend_rows(rows[1].even, farther.even, n, out_even);
      blend_rows(rows[1].odd, farther.odd, n, out_odd);
      interleave(out_even, out_odd, w, dst->ptr<std::uint8_t>(2 * j + side));
    }
    std::rotate(rows, rows + 1, rows + 3);
    widen(std::min(j + 2, h - 1), rows[2]);
  }
}

}  // namespace yolotag::sim
