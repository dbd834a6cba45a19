#include "bt601.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "cpu_features.hpp"

namespace yolotag::sim {
namespace {
// OpenCV's BT.601 coefficients, scaled by 2^20.
constexpr int kShift = 20;
constexpr int kHalf = 1 << (kShift - 1);
constexpr int kRY = 269484, kGY = 528482, kBY = 102760;               // -> Y (16..235)
constexpr int kRU = -155188, kGU = -305135, kBU = 460324;             // -> Cb
constexpr int kRV = 460324, kGV = -385875, kBV = -74448;              // -> Cr
constexpr int kYC = 1220542, kUB = 2116026, kUG = -409993, kVG = -852492, kVR = 1673527;  // back

inline std::uint8_t saturate(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

inline std::uint8_t luma_of(int b, int g, int r) {
  return saturate((kRY * r + kGY * g + kBY * b + kHalf + (16 << kShift)) >> kShift);
}
inline void chroma_of(int b, int g, int r, std::uint8_t* cb, std::uint8_t* cr) {
  *cb = saturate((kRU * r + kGU * g + kBU * b + kHalf + (128 << kShift)) >> kShift);
  *cr = saturate((kRV * r + kGV * g + kBV * b + kHalf + (128 << kShift)) >> kShift);
}

// Pixels [x0, width) of row pair (rows 2j, 2j + 1), one pixel at a time.
void to_yuv_scalar(const std::uint8_t* row0, const std::uint8_t* row1, std::uint8_t* y0, std::uint8_t* y1,
                   std::uint8_t* cb, std::uint8_t* cr, int x0, int width) {
  for (int x = x0; x < width; ++x) {
    const std::uint8_t* p = row0 + 3 * x;
    const std::uint8_t* q = row1 + 3 * x;
    y0[x] = luma_of(p[0], p[1], p[2]);
    y1[x] = luma_of(q[0], q[1], q[2]);
    if (x % 2 == 0) chroma_of(p[0], p[1], p[2], cb + x / 2, cr + x / 2);
  }
}

inline void bgr_of(int luma, int cb, int cr, std::uint8_t* px) {
  const int u = cb - 128, v = cr - 128;
  const int y = std::max(0, luma - 16) * kYC;
  px[0] = saturate((y + kHalf + kUB * u) >> kShift);
  px[1] = saturate((y + kHalf + kVG * v + kUG * u) >> kShift);
  px[2] = saturate((y + kHalf + kVR * v) >> kShift);
}

void to_bgr_scalar(const std::uint8_t* y0, const std::uint8_t* y1, const std::uint8_t* cb, const std::uint8_t* cr,
                   std::uint8_t* row0, std::uint8_t* row1, int x0, int width) {
  for (int x = x0; x < width; ++x) {
    bgr_of(y0[x], cb[x / 2], cr[x / 2], row0 + 3 * x);
    bgr_of(y1[x], cb[x / 2], cr[x / 2], row1 + 3 * x);
  }
}

#if defined(YOLOTAG_SIM_HAVE_AVX2)

// Byte shuffles between 16 BGR pixels (48 bytes, three 16-byte chunks) and their three
// 16-byte channel vectors: byte 3k + c of the pixels is byte k of channel c.
struct ShuffleMasks {
  alignas(16) std::int8_t gather[3][3][16];   // [channel][chunk]: chunk -> channel bytes
  alignas(16) std::int8_t scatter[3][3][16];  // [chunk][channel]: channel -> chunk bytes
  ShuffleMasks() {
    for (int c = 0; c < 3; ++c)
      for (int q = 0; q < 3; ++q)
        for (int i = 0; i < 16; ++i) gather[c][q][i] = scatter[q][c][i] = -128;  // zero
    for (int k = 0; k < 16; ++k)
      for (int c = 0; c < 3; ++c) {
        const int n = 3 * k + c;
        gather[c][n / 16][k] = static_cast<std::int8_t>(n % 16);
        scatter[n / 16][c][n % 16] = static_cast<std::int8_t>(k);
      }
  }
};
const ShuffleMasks& masks() {
  static const ShuffleMasks m;
  return m;
}

YOLOTAG_SIM_TARGET_AVX2 inline __m128i mask_at(const std::int8_t* m) { return _mm_load_si128(reinterpret_cast<const __m128i*>(m)); }

YOLOTAG_SIM_TARGET_AVX2 inline void load_bgr16(const std::uint8_t* p, __m128i channel[3]) {
  const ShuffleMasks& m = masks();
  const __m128i q[3] = {_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)),
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16)),
                        _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 32))};
  for (int c = 0; c < 3; ++c)
    channel[c] = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(q[0], mask_at(m.gather[c][0])),
                                           _mm_shuffle_epi8(q[1], mask_at(m.gather[c][1]))),
                              _mm_shuffle_epi8(q[2], mask_at(m.gather[c][2])));
}

YOLOTAG_SIM_TARGET_AVX2 inline void store_bgr16(const __m128i channel[3], std::uint8_t* p) {
  const ShuffleMasks& m = masks();
  for (int q = 0; q < 3; ++q) {
    const __m128i chunk = _mm_or_si128(_mm_or_si128(_mm_shuffle_epi8(channel[0], mask_at(m.scatter[q][0])),
                                                    _mm_shuffle_epi8(channel[1], mask_at(m.scatter[q][1]))),
                                       _mm_shuffle_epi8(channel[2], mask_at(m.scatter[q][2])));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p + 16 * q), chunk);
  }
}

// (cb * b + cg * g + cr * r + bias) >> 20 on 8 lanes.
YOLOTAG_SIM_TARGET_AVX2 inline __m256i weigh(__m256i b, __m256i g, __m256i r, int cb, int cg, int cr, int bias) {
  const __m256i s = _mm256_add_epi32(_mm256_add_epi32(_mm256_mullo_epi32(b, _mm256_set1_epi32(cb)),
                                                      _mm256_mullo_epi32(g, _mm256_set1_epi32(cg))),
                                     _mm256_mullo_epi32(r, _mm256_set1_epi32(cr)));
  return _mm256_srai_epi32(_mm256_add_epi32(s, _mm256_set1_epi32(bias)), kShift);
}

// 16 ints (lo: 0-7, hi: 8-15) -> 16 bytes, saturated like saturate_cast<uchar>.
YOLOTAG_SIM_TARGET_AVX2 inline __m128i to_bytes16(__m256i lo, __m256i hi) {
  const __m256i words = _mm256_permute4x64_epi64(_mm256_packs_epi32(lo, hi), 0xD8);
  return _mm_packus_epi16(_mm256_castsi256_si128(words), _mm256_extracti128_si256(words, 1));
}
// 8 ints -> 8 bytes (low half).
YOLOTAG_SIM_TARGET_AVX2 inline __m128i to_bytes8(__m256i v) {
  const __m128i words = _mm_packs_epi32(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
  return _mm_packus_epi16(words, words);
}

// Luma of the 8 pixels starting at byte `first` of the channel vectors.
YOLOTAG_SIM_TARGET_AVX2 inline __m256i luma8(const __m128i c[3], int first) {
  const __m128i b = first ? _mm_srli_si128(c[0], 8) : c[0];
  const __m128i g = first ? _mm_srli_si128(c[1], 8) : c[1];
  const __m128i r = first ? _mm_srli_si128(c[2], 8) : c[2];
  return weigh(_mm256_cvtepu8_epi32(b), _mm256_cvtepu8_epi32(g), _mm256_cvtepu8_epi32(r), kBY, kGY, kRY,
               kHalf + (16 << kShift));
}
YOLOTAG_SIM_TARGET_AVX2 inline __m128i luma16(const __m128i c[3]) { return to_bytes16(luma8(c, 0), luma8(c, 8)); }

YOLOTAG_SIM_TARGET_AVX2 int to_yuv_avx2(const std::uint8_t* row0, const std::uint8_t* row1, std::uint8_t* y0, std::uint8_t* y1,
                             std::uint8_t* cb, std::uint8_t* cr, int width) {
  const __m128i even = _mm_setr_epi8(0, 2, 4, 6, 8, 10, 12, 14, -128, -128, -128, -128, -128, -128, -128, -128);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    __m128i c[3];
    load_bgr16(row0 + 3 * x, c);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y0 + x), luma16(c));
    // Chroma of the even pixels (each 2x2 block's top-left).
    const __m256i b = _mm256_cvtepu8_epi32(_mm_shuffle_epi8(c[0], even));
    const __m256i g = _mm256_cvtepu8_epi32(_mm_shuffle_epi8(c[1], even));
    const __m256i r = _mm256_cvtepu8_epi32(_mm_shuffle_epi8(c[2], even));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cb + x / 2), to_bytes8(weigh(b, g, r, kBU, kGU, kRU, kHalf + (128 << kShift))));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cr + x / 2), to_bytes8(weigh(b, g, r, kBV, kGV, kRV, kHalf + (128 << kShift))));
    load_bgr16(row1 + 3 * x, c);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(y1 + x), luma16(c));
  }
  return x;
}

YOLOTAG_SIM_TARGET_AVX2 int to_bgr_avx2(const std::uint8_t* y0, const std::uint8_t* y1, const std::uint8_t* cb,
                             const std::uint8_t* cr, std::uint8_t* row0, std::uint8_t* row1, int width) {
  const __m256i first = _mm256_setr_epi32(0, 0, 1, 1, 2, 2, 3, 3), second = _mm256_setr_epi32(4, 4, 5, 5, 6, 6, 7, 7);
  const __m256i c128 = _mm256_set1_epi32(128), half = _mm256_set1_epi32(kHalf);
  int x = 0;
  for (; x + 16 <= width; x += 16) {
    const __m256i u = _mm256_sub_epi32(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(cb + x / 2))), c128);
    const __m256i v = _mm256_sub_epi32(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(cr + x / 2))), c128);
    // Per chroma sample: the terms added to the scaled luma, then each for its two pixels.
    const __m256i bt = _mm256_add_epi32(half, _mm256_mullo_epi32(u, _mm256_set1_epi32(kUB)));
    const __m256i gt = _mm256_add_epi32(_mm256_add_epi32(half, _mm256_mullo_epi32(v, _mm256_set1_epi32(kVG))),
                                        _mm256_mullo_epi32(u, _mm256_set1_epi32(kUG)));
    const __m256i rt = _mm256_add_epi32(half, _mm256_mullo_epi32(v, _mm256_set1_epi32(kVR)));
    const __m256i terms[3][2] = {{_mm256_permutevar8x32_epi32(bt, first), _mm256_permutevar8x32_epi32(bt, second)},
                                 {_mm256_permutevar8x32_epi32(gt, first), _mm256_permutevar8x32_epi32(gt, second)},
                                 {_mm256_permutevar8x32_epi32(rt, first), _mm256_permutevar8x32_epi32(rt, second)}};
    const std::uint8_t* luma_rows[2] = {y0 + x, y1 + x};
    std::uint8_t* out_rows[2] = {row0 + 3 * x, row1 + 3 * x};
    for (int r = 0; r < 2; ++r) {
      // max(0, luma - 16) * kYC, 16 pixels.
      const __m128i l = _mm_subs_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(luma_rows[r])), _mm_set1_epi8(16));
      const __m256i ylo = _mm256_mullo_epi32(_mm256_cvtepu8_epi32(l), _mm256_set1_epi32(kYC));
      const __m256i yhi = _mm256_mullo_epi32(_mm256_cvtepu8_epi32(_mm_srli_si128(l, 8)), _mm256_set1_epi32(kYC));
      __m128i c[3];
      for (int k = 0; k < 3; ++k)
        c[k] = to_bytes16(_mm256_srai_epi32(_mm256_add_epi32(ylo, terms[k][0]), kShift),
                          _mm256_srai_epi32(_mm256_add_epi32(yhi, terms[k][1]), kShift));
      store_bgr16(c, out_rows[r]);
    }
  }
  return x;
}
#endif

bool avx2() {
#if defined(YOLOTAG_SIM_HAVE_AVX2)
  return cpu_has_avx2();
#else
  return false;
#endif
}

void check_even(const cv::Mat& m, const char* what) {
  if (m.cols % 2 || m.rows % 2 || m.empty()) throw std::invalid_argument(std::string(what) + " needs an even, non-empty size");
}
}  // namespace

void bgr_to_yuv420(const cv::Mat& bgr, cv::Mat& y, cv::Mat& cb, cv::Mat& cr) {
  check_even(bgr, "bgr_to_yuv420");
  CV_Assert(bgr.type() == CV_8UC3 && y.size() == bgr.size() && cb.cols * 2 == bgr.cols && cb.rows * 2 == bgr.rows &&
            cr.size() == cb.size());
  if (!avx2()) {  // OpenCV's own SIMD code beats the scalar loops below
    cv::Mat i420;
    cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
    const int h = bgr.rows, cw = cb.cols, ch = cb.rows;
    i420.rowRange(0, h).copyTo(y);
    cv::Mat(ch, cw, CV_8UC1, i420.ptr(h)).copyTo(cb);
    cv::Mat(ch, cw, CV_8UC1, i420.ptr(h) + static_cast<std::size_t>(cw) * ch).copyTo(cr);
    return;
  }
  for (int j = 0; j < bgr.rows / 2; ++j) {
    const std::uint8_t* row0 = bgr.ptr<std::uint8_t>(2 * j);
    const std::uint8_t* row1 = bgr.ptr<std::uint8_t>(2 * j + 1);
    std::uint8_t *y0 = y.ptr<std::uint8_t>(2 * j), *y1 = y.ptr<std::uint8_t>(2 * j + 1);
    int x = 0;
#if defined(YOLOTAG_SIM_HAVE_AVX2)
    x = to_yuv_avx2(row0, row1, y0, y1, cb.ptr<std::uint8_t>(j), cr.ptr<std::uint8_t>(j), bgr.cols);
#endif
    to_yuv_scalar(row0, row1, y0, y1, cb.ptr<std::uint8_t>(j), cr.ptr<std::uint8_t>(j), x, bgr.cols);
  }
}

void yuv420_to_bgr(const cv::Mat& y, const cv::Mat& cb, const cv::Mat& cr, cv::Mat& bgr) {
  check_even(y, "yuv420_to_bgr");
  CV_Assert(bgr.type() == CV_8UC3 && y.size() == bgr.size() && cb.cols * 2 == y.cols && cb.rows * 2 == y.rows &&
            cr.size() == cb.size());
  if (!avx2()) {
    const int h = y.rows, cw = cb.cols, ch = cb.rows;
    cv::Mat i420(h * 3 / 2, y.cols, CV_8UC1);
    y.copyTo(i420.rowRange(0, h));
    cb.copyTo(cv::Mat(ch, cw, CV_8UC1, i420.ptr(h)));
    cr.copyTo(cv::Mat(ch, cw, CV_8UC1, i420.ptr(h) + static_cast<std::size_t>(cw) * ch));
    cv::cvtColor(i420, bgr, cv::COLOR_YUV2BGR_I420);
    return;
  }
  for (int j = 0; j < y.rows / 2; ++j) {
    const std::uint8_t *y0 = y.ptr<std::uint8_t>(2 * j), *y1 = y.ptr<std::uint8_t>(2 * j + 1);
    std::uint8_t* row0 = bgr.ptr<std::uint8_t>(2 * j);
    std::uint8_t* row1 = bgr.ptr<std::uint8_t>(2 * j + 1);
    int x = 0;
#if defined(YOLOTAG_SIM_HAVE_AVX2)
    x = to_bgr_avx2(y0, y1, cb.ptr<std::uint8_t>(j), cr.ptr<std::uint8_t>(j), row0, row1, y.cols);
#endif
    to_bgr_scalar(y0, y1, cb.ptr<std::uint8_t>(j), cr.ptr<std::uint8_t>(j), row0, row1, x, y.cols);
  }
}

}  // namespace yolotag::sim
