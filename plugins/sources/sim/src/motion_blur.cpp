#include "motion_blur.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "cpu_features.hpp"

namespace yolotag::sim {
namespace {
constexpr int kTile = MotionField::kTile;
constexpr int kPad = 40;         // border added around the sharp plane: reads never leave it
constexpr double kMaxHalf = 38;  // longest half blur, full-resolution pixels
constexpr int kMaxSamples = 80;

struct TapSet {
  std::ptrdiff_t offset;  // from the output sample's position in the padded plane
  std::uint16_t w[4];     // bilinear weights (sum 256) of offset, +1 sample, +1 row, +1 both
};

// A tap at whole offset (ix, iy) samples with 1/256 fractions (fx, fy) towards +x and +y.
inline void set_tap(int ix, int iy, int fx, int fy, std::ptrdiff_t step, TapSet* t) {
  t->offset = static_cast<std::ptrdiff_t>(iy) * step + ix;
  t->w[0] = static_cast<std::uint16_t>((256 - fx) * (256 - fy) >> 8);
  t->w[1] = static_cast<std::uint16_t>(fx * (256 - fy) >> 8);
  t->w[2] = static_cast<std::uint16_t>((256 - fx) * fy >> 8);
  t->w[3] = static_cast<std::uint16_t>(256 - t->w[0] - t->w[1] - t->w[2]);
}

// The samples along the segment s * v, s in [-1/2, 1/2] (k_samples of them, evenly spaced):
// offset into the padded plane and 8-bit bilinear weights.
void fill_tap(int k, int k_samples, double vx, double vy, std::ptrdiff_t step, TapSet* t) {
  const double s = static_cast<double>(k) / (k_samples - 1) - 0.5;
  const double ox = s * vx, oy = s * vy;
  const int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
  set_tap(ix, iy, static_cast<int>((ox - ix) * 256.0 + 0.5), static_cast<int>((oy - iy) * 256.0 + 0.5), step, t);
}
}  // namespace

#if defined(YOLOTAG_SIM_HAVE_AVX2)
namespace {

YOLOTAG_SIM_TARGET_AVX2 inline void tap_weights(const TapSet& t, __m256i w[4]) {
  for (int q = 0; q < 4; ++q) w[q] = _mm256_set1_epi16(static_cast<short>(t.w[q]));
}
// (upper * w0 + upper_right * w1 + lower * w2 + lower_right * w3) >> 8, 16 lanes.
YOLOTAG_SIM_TARGET_AVX2 inline __m256i bilinear16(const __m256i w[4], __m256i a0, __m256i a1, __m256i b0, __m256i b1) {
  const __m256i s = _mm256_add_epi16(_mm256_add_epi16(_mm256_mullo_epi16(a0, w[0]), _mm256_mullo_epi16(a1, w[1])),
                                     _mm256_add_epi16(_mm256_mullo_epi16(b0, w[2]), _mm256_mullo_epi16(b1, w[3])));
  return _mm256_srli_epi16(s, 8);
}
// 16 tap sums -> 16 means (bytes).
YOLOTAG_SIM_TARGET_AVX2 inline __m128i mean16(__m256i acc, __m256i round, __m256i inv) {
  const __m256i m = _mm256_mulhi_epu16(_mm256_add_epi16(acc, round), inv);
  return _mm_packus_epi16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
}
YOLOTAG_SIM_TARGET_AVX2 inline __m256i load16(const std::uint8_t* q) {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(q)));
}
// Rows q and q + 2 rows of 8 samples each, side by side.
YOLOTAG_SIM_TARGET_AVX2 inline __m256i load8x2(const std::uint8_t* q, std::ptrdiff_t two_rows) {
  const __m128i lo = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
  const __m128i hi = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + two_rows));
  return _mm256_cvtepu8_epi16(_mm_unpacklo_epi64(lo, hi));
}

// fill_tap for taps 0 .. k_samples - 1, four at a time: the same double operations (division,
// floor, truncation) on each lane, so the same taps; baseline x86-64 has no floor instruction
// and this setup otherwise costs as much as the filtering of a 16x16 tile. The last group is
// filled whole: `taps` holds k_samples rounded up to a multiple of 4 (the extra ones unused).
YOLOTAG_SIM_TARGET_AVX2 void fill_taps_avx2(int k_samples, double vx, double vy, std::ptrdiff_t step, TapSet* taps) {
  const __m256d den = _mm256_set1_pd(static_cast<double>(k_samples - 1)), half = _mm256_set1_pd(0.5);
  const __m256d dvx = _mm256_set1_pd(vx), dvy = _mm256_set1_pd(vy);
  const __m256d scale = _mm256_set1_pd(256.0);
  for (int k = 0; k < k_samples; k += 4) {
    const __m256d kk = _mm256_set_pd(k + 3, k + 2, k + 1, k);
    const __m256d sv = _mm256_sub_pd(_mm256_div_pd(kk, den), half);
    const __m256d ox = _mm256_mul_pd(sv, dvx), oy = _mm256_mul_pd(sv, dvy);
    const __m256d fox = _mm256_floor_pd(ox), foy = _mm256_floor_pd(oy);
    alignas(16) int ix[4], iy[4], fx[4], fy[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(ix), _mm256_cvttpd_epi32(fox));
    _mm_store_si128(reinterpret_cast<__m128i*>(iy), _mm256_cvttpd_epi32(foy));
    // ox - ix with ix converted back to double is ox - floor(ox): the same value.
    _mm_store_si128(reinterpret_cast<__m128i*>(fx),
                    _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(ox, fox), scale), half)));
    _mm_store_si128(reinterpret_cast<__m128i*>(fy),
                    _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(oy, foy), scale), half)));
    for (int q = 0; q < 4; ++q) set_tap(ix[q], iy[q], fx[q], fy[q], step, &taps[k + q]);
  }
}

// The single-channel tile kernel of blur_plane with 256-bit registers, for CPUs that have
// AVX2 (checked at run time; the build targets baseline x86-64): 16-sample tiles two rows at
// a time, 8-sample tiles four rows at a time (rows y, y + 1 in the low half, y + 2, y + 3 in
// the high half). The same integer arithmetic as blur_plane's, so the same result to the bit.
// `src` is the tile's first sample in the padded plane, `dst` in the output; returns the
// first row left to blur.
YOLOTAG_SIM_TARGET_AVX2 int blur_tile_avx2(const std::uint8_t* src, std::ptrdiff_t src_step, std::uint8_t* dst,
                                std::ptrdiff_t dst_step, int tw, int th, const TapSet* taps, int k_samples,
                                std::uint16_t round, std::uint16_t inv) {
  const __m256i vround = _mm256_set1_epi16(static_cast<short>(round)), vinv = _mm256_set1_epi16(static_cast<short>(inv));
  int y0 = 0;
  if (tw == 16) {
    for (; y0 + 2 <= th; y0 += 2) {
      const std::uint8_t* base = src + y0 * src_step;
      __m256i acc0 = _mm256_setzero_si256(), acc1 = _mm256_setzero_si256();
      for (int k = 0; k < k_samples; ++k) {
        __m256i w[4];
        tap_weights(taps[k], w);
        const std::uint8_t* p = base + taps[k].offset;
        const __m256i a0 = load16(p), a1 = load16(p + 1);
        const __m256i b0 = load16(p + src_step), b1 = load16(p + src_step + 1);
        const __m256i c0 = load16(p + 2 * src_step), c1 = load16(p + 2 * src_step + 1);
        acc0 = _mm256_add_epi16(acc0, bilinear16(w, a0, a1, b0, b1));
        acc1 = _mm256_add_epi16(acc1, bilinear16(w, b0, b1, c0, c1));
      }
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + y0 * dst_step), mean16(acc0, vround, vinv));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + (y0 + 1) * dst_step), mean16(acc1, vround, vinv));
    }
  } else if (tw == 8) {
    const std::ptrdiff_t two_rows = 2 * src_step;
    for (; y0 + 4 <= th; y0 += 4) {
      const std::uint8_t* base = src + y0 * src_step;
      __m256i acc0 = _mm256_setzero_si256(), acc1 = _mm256_setzero_si256();  // rows y | y+2, y+1 | y+3
      for (int k = 0; k < k_samples; ++k) {
        __m256i w[4];
        tap_weights(taps[k], w);
        const std::uint8_t* p = base + taps[k].offset;
        const __m256i a0 = load8x2(p, two_rows), a1 = load8x2(p + 1, two_rows);
        const __m256i b0 = load8x2(p + src_step, two_rows), b1 = load8x2(p + src_step + 1, two_rows);
        const __m256i c0 = load8x2(p + two_rows, two_rows), c1 = load8x2(p + two_rows + 1, two_rows);
        acc0 = _mm256_add_epi16(acc0, bilinear16(w, a0, a1, b0, b1));
        acc1 = _mm256_add_epi16(acc1, bilinear16(w, b0, b1, c0, c1));
      }
      const __m128i even = mean16(acc0, vround, vinv), odd = mean16(acc1, vround, vinv);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + y0 * dst_step), even);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + (y0 + 1) * dst_step), odd);
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + (y0 + 2) * dst_step), _mm_srli_si128(even, 8));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + (y0 + 3) * dst_step), _mm_srli_si128(odd, 8));
    }
  }
  return y0;
}
}  // namespace
#endif

namespace {
// exposure_motion with the start and end poses already inverted (once per frame, not per tile).
Eigen::Vector2d motion_of(const CameraModel& lens, const Eigen::Vector3d& p_world,
                          const Eigen::Isometry3d& start_from_world, const Eigen::Isometry3d& end_from_world) {
  cv::Point2d a, b;
  if (!lens.project(start_from_world * p_world, &a) || !lens.project(end_from_world * p_world, &b))
    return Eigen::Vector2d::Zero();
  return Eigen::Vector2d(b.x - a.x, b.y - a.y);
}
}  // namespace

Eigen::Vector2d exposure_motion(const CameraModel& lens, const RayTable& rays, const ExposurePoses& poses, int col,
                                int row, float depth) {
  const Eigen::Vector3d p_world = poses.mid * (rays.ray(col, row) * static_cast<double>(depth));
  return motion_of(lens, p_world, poses.start.inverse(), poses.end.inverse());
}

MotionField exposure_motion_field(const Renderer& renderer, const std::vector<float>& depth,
                                  const ExposurePoses& poses) {
  const CameraModel& lens = renderer.lens();
  const int w = lens.width(), h = lens.height();
  MotionField field;
  field.cols = (w + kTile - 1) / kTile;
  field.rows = (h + kTile - 1) / kTile;
  field.motion.resize(static_cast<std::size_t>(field.cols) * field.rows);
  const Eigen::Isometry3d start_from_world = poses.start.inverse(), end_from_world = poses.end.inverse();
  for (int j = 0; j < field.rows; ++j)
    for (int i = 0; i < field.cols; ++i) {
      const int tx = i * kTile, ty = j * kTile;
      const int cc = tx + std::min(kTile, w - tx) / 2, cr = ty + std::min(kTile, h - ty) / 2;
      const float d = renderer.distance(poses.mid, cc, cr, depth);
      const Eigen::Vector3d p_world = poses.mid * (renderer.rays().ray(cc, cr) * static_cast<double>(d));
      Eigen::Vector2d v = motion_of(lens, p_world, start_from_world, end_from_world);
      const double len = v.norm();
      if (len > 2 * kMaxHalf) v *= 2 * kMaxHalf / len;
      field.motion[static_cast<std::size_t>(j) * field.cols + i] = v.cast<float>();
    }
  return field;
}

void blur_plane(const cv::Mat& sharp, const MotionField& field, int subsampling, cv::Mat* out) {
  if (sharp.type() != CV_8UC1) throw std::invalid_argument("blur_plane needs a CV_8UC1 plane");
  const int w = sharp.cols, h = sharp.rows;
  const int ts = kTile / subsampling;  // tile size in this plane's samples
  cv::Mat padded;
  // ISOLATED: the plane is a view into a padded buffer, whose padding is not image.
  cv::copyMakeBorder(sharp, padded, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  out->create(h, w, sharp.type());
  for (int ty = 0, tj = 0; ty < h; ty += ts, ++tj) {
    const int th = std::min(ts, h - ty);
    for (int tx = 0, ti = 0; tx < w; tx += ts, ++ti) {
      const int tw = std::min(ts, w - tx);
      Eigen::Vector2d v = field.at(std::min(ti, field.cols - 1), std::min(tj, field.rows - 1)).cast<double>() /
                          static_cast<double>(subsampling);
      double len = v.norm();
      // Reads must stay inside the padding: longer motions than exposure_motion_field gives
      // (2 kMaxHalf, with slack for its float rounding) are shortened to that.
      if (len > 2 * kMaxHalf + 0.5) {
        v *= 2 * kMaxHalf / len;
        len = 2 * kMaxHalf;
      }
      if (len < 0.3) {
        for (int y = 0; y < th; ++y) std::copy_n(sharp.ptr<std::uint8_t>(ty + y) + tx, tw, out->ptr<std::uint8_t>(ty + y) + tx);
        continue;
      }
      const int k_samples = std::min(static_cast<int>(std::ceil(len)) + 1, kMaxSamples);
      TapSet taps[kMaxSamples + 3];  // fill_taps_avx2 fills whole groups of four
      const std::ptrdiff_t below = static_cast<std::ptrdiff_t>(padded.step[0]);  // one row down
#if defined(YOLOTAG_SIM_HAVE_AVX2)
      if (cpu_has_avx2()) {
        fill_taps_avx2(k_samples, v.x(), v.y(), below, taps);
      } else
#endif
      {
        for (int k = 0; k < k_samples; ++k) fill_tap(k, k_samples, v.x(), v.y(), below, &taps[k]);
      }
      // Each output sample: the mean over the taps of the bilinear value, in 16-bit fixed point
      // (each tap's value <= 255, at most 80 taps: the sum stays below 2^16).
      const std::uint16_t inv = static_cast<std::uint16_t>((65536u + k_samples / 2) / k_samples);
      const std::uint16_t round = static_cast<std::uint16_t>(k_samples / 2);
      int y0 = 0;
#if defined(YOLOTAG_SIM_HAVE_AVX2)
      if ((tw == 16 || tw == 8) && cpu_has_avx2())
        y0 = blur_tile_avx2(padded.ptr<std::uint8_t>(ty + kPad) + (tx + kPad), below, out->ptr<std::uint8_t>(ty) + tx,
                            static_cast<std::ptrdiff_t>(out->step[0]), tw, th, taps, k_samples, round, inv);
#endif
#if defined(__SSE2__)
      // Tiles of 8 or 16 samples (every plane but the last, partial column of
      // tiles): two rows at a time, so each tap reads three source rows instead of four, and
      // each row with one load for the samples and one for their right neighbours. The same
      // arithmetic as the general loop below, so the same result to the bit.
      if (tw == 16 || tw == 8) {
        const __m128i zero = _mm_setzero_si128();
        const __m128i vround = _mm_set1_epi16(static_cast<short>(round)), vinv = _mm_set1_epi16(static_cast<short>(inv));
        for (; y0 + 2 <= th; y0 += 2) {
          const std::uint8_t* base = padded.ptr<std::uint8_t>(ty + y0 + kPad) + (tx + kPad);
          __m128i acc[2][2] = {{zero, zero}, {zero, zero}};  // [row][low/high 8 samples]
          for (int k = 0; k < k_samples; ++k) {
            const TapSet& t = taps[k];
            const std::uint8_t* p = base + t.offset;
            const __m128i w0 = _mm_set1_epi16(static_cast<short>(t.w[0])), w1 = _mm_set1_epi16(static_cast<short>(t.w[1]));
            const __m128i w2 = _mm_set1_epi16(static_cast<short>(t.w[2])), w3 = _mm_set1_epi16(static_cast<short>(t.w[3]));
            __m128i here[3], right[3];  // source rows r, r + 1, r + 2
            for (int r = 0; r < 3; ++r) {
              const std::uint8_t* q = p + r * below;
              if (tw == 16) {
                here[r] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
                right[r] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 1));
              } else {
                here[r] = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
                right[r] = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q + 1));
              }
            }
            for (int half = 0; half < (tw == 16 ? 2 : 1); ++half) {
              auto widen = [&](__m128i v) { return half ? _mm_unpackhi_epi8(v, zero) : _mm_unpacklo_epi8(v, zero); };
              const __m128i a0 = widen(here[0]), a1 = widen(right[0]);
              const __m128i b0 = widen(here[1]), b1 = widen(right[1]);
              const __m128i c0 = widen(here[2]), c1 = widen(right[2]);
              const __m128i bw0 = _mm_mullo_epi16(b0, w0), bw1 = _mm_mullo_epi16(b1, w1);
              __m128i top = _mm_add_epi16(_mm_mullo_epi16(a0, w0), _mm_mullo_epi16(a1, w1));
              top = _mm_add_epi16(top, _mm_add_epi16(_mm_mullo_epi16(b0, w2), _mm_mullo_epi16(b1, w3)));
              __m128i bottom = _mm_add_epi16(bw0, bw1);
              bottom = _mm_add_epi16(bottom, _mm_add_epi16(_mm_mullo_epi16(c0, w2), _mm_mullo_epi16(c1, w3)));
              acc[0][half] = _mm_add_epi16(acc[0][half], _mm_srli_epi16(top, 8));
              acc[1][half] = _mm_add_epi16(acc[1][half], _mm_srli_epi16(bottom, 8));
            }
          }
          for (int r = 0; r < 2; ++r) {
            std::uint8_t* o = out->ptr<std::uint8_t>(ty + y0 + r) + tx;
            const __m128i lo = _mm_mulhi_epu16(_mm_add_epi16(acc[r][0], vround), vinv);
            if (tw == 16) {
              const __m128i hi = _mm_mulhi_epu16(_mm_add_epi16(acc[r][1], vround), vinv);
              _mm_storeu_si128(reinterpret_cast<__m128i*>(o), _mm_packus_epi16(lo, hi));
            } else {
              _mm_storel_epi64(reinterpret_cast<__m128i*>(o), _mm_packus_epi16(lo, lo));
            }
          }
        }
      }
#endif
      for (int y = y0; y < th; ++y) {
        const std::uint8_t* base = padded.ptr<std::uint8_t>(ty + y + kPad) + (tx + kPad);
        std::uint8_t* o = out->ptr<std::uint8_t>(ty + y) + tx;
        int j = 0;
#if defined(__SSE2__)
        const __m128i zero = _mm_setzero_si128();
        auto load8 = [&](const std::uint8_t* p) {
          return _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)), zero);
        };
        for (; j + 8 <= tw; j += 8) {
          __m128i acc = _mm_setzero_si128();
          for (int k = 0; k < k_samples; ++k) {
            const TapSet& t = taps[k];
            const std::uint8_t* s0 = base + t.offset + j;
            __m128i sum = _mm_mullo_epi16(load8(s0), _mm_set1_epi16(static_cast<short>(t.w[0])));
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s0 + 1), _mm_set1_epi16(static_cast<short>(t.w[1]))));
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s0 + below), _mm_set1_epi16(static_cast<short>(t.w[2]))));
            sum = _mm_add_epi16(sum, _mm_mullo_epi16(load8(s0 + below + 1), _mm_set1_epi16(static_cast<short>(t.w[3]))));
            acc = _mm_add_epi16(acc, _mm_srli_epi16(sum, 8));
          }
          acc = _mm_mulhi_epu16(_mm_add_epi16(acc, _mm_set1_epi16(static_cast<short>(round))),
                                _mm_set1_epi16(static_cast<short>(inv)));
          _mm_storel_epi64(reinterpret_cast<__m128i*>(o + j), _mm_packus_epi16(acc, acc));
        }
#endif
        for (; j < tw; ++j) {
          std::uint32_t acc = 0;
          for (int k = 0; k < k_samples; ++k) {
            const TapSet& t = taps[k];
            const std::uint8_t* s0 = base + t.offset + j;
            acc += (t.w[0] * s0[0] + t.w[1] * s0[1] + t.w[2] * s0[below] + t.w[3] * s0[below + 1]) >> 8;
          }
          o[j] = static_cast<std::uint8_t>(std::min<std::uint32_t>(((acc + round) * inv) >> 16, 255u));
        }
      }
    }
  }
}

void apply_motion_blur(const MotionField& field, PlanarImage* image) {
  cv::Mat blurred;
  for (int i = 0; i < image->plane_count(); ++i) {
    blur_plane(image->plane(i), field, image->subsampling(i), &blurred);
    blurred.copyTo(image->plane(i));
  }
}

}  // namespace yolotag::sim
