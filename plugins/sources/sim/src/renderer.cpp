#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "upsample.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace yolotag::sim {
namespace {

// a * (256 - w) + b * w in 8-bit fixed point on the two 16-bit lanes of a word.
inline std::uint32_t lerp_lanes(std::uint32_t a, std::uint32_t b, std::uint32_t w) {
  return ((a * (256u - w) + b * w) >> 8) & 0x00ff00ffu;
}

// Texel coordinates (texel centres at .5) -> the top-left texel of the 2x2 neighbourhood and
// 8-bit weights of its right and lower neighbours.
struct TexelTap {
  int iu, iv;
  std::uint32_t wu, wv;
};

inline TexelTap texel_tap(const TextureLevel& level, float tu, float tv) {
  const int w = level.width, h = level.height;
  float fu = std::clamp(tu - 0.5f, 0.f, static_cast<float>(w) - 1.001f);
  float fv = std::clamp(tv - 0.5f, 0.f, static_cast<float>(h) - 1.001f);
  const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  return {iu, iv, static_cast<std::uint32_t>((fu - iu) * 256.f), static_cast<std::uint32_t>((fv - iv) * 256.f)};
}

// Bilinear fetch of a BGRA8 texel grid, two channels per 32-bit lane pair at once
// (blue/red in one word, green/alpha in the other; 8-bit weights keep every lane < 2^16).
inline std::uint32_t fetch_bilinear(const TextureLevel& level, const TexelTap& tap) {
  const int w = level.width;
  const std::uint32_t wu = tap.wu, wv = tap.wv;
  const std::uint32_t* p = level.texels.data() + static_cast<std::size_t>(tap.iv) * w + tap.iu;
#if defined(__SSE2__)
  // Each row's two texels interleaved per channel as 16-bit lanes (a0 b0 a1 b1 ...), so one
  // madd gives a*(256-wu) + b*wu for all four channels; the same again down the column.
  const __m128i zero = _mm_setzero_si128();
  const __m128i wx = _mm_set1_epi32(static_cast<int>((wu << 16) | (256u - wu)));
  const __m128i wy = _mm_set1_epi32(static_cast<int>((wv << 16) | (256u - wv)));
  const __m128i top = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
  const __m128i bot = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p + w));
  const __m128i t = _mm_madd_epi16(_mm_unpacklo_epi8(_mm_unpacklo_epi8(top, _mm_srli_si128(top, 4)), zero), wx);
  const __m128i b = _mm_madd_epi16(_mm_unpacklo_epi8(_mm_unpacklo_epi8(bot, _mm_srli_si128(bot, 4)), zero), wx);
  const __m128i tb = _mm_packs_epi32(_mm_srli_epi32(t, 8), _mm_srli_epi32(b, 8));  // t0..t3 b0..b3
  const __m128i r = _mm_srli_epi32(_mm_madd_epi16(_mm_unpacklo_epi16(tb, _mm_srli_si128(tb, 8)), wy), 8);
  const __m128i r16 = _mm_packs_epi32(r, r);
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_packus_epi16(r16, r16)));
#else
  const std::uint32_t a = p[0], b = p[1], c = p[w], d = p[w + 1];
  const std::uint32_t m = 0x00ff00ffu;
  const std::uint32_t rb = lerp_lanes(lerp_lanes(a & m, b & m, wu), lerp_lanes(c & m, d & m, wu), wv);
  const std::uint32_t ga = lerp_lanes(lerp_lanes((a >> 8) & m, (b >> 8) & m, wu), lerp_lanes((c >> 8) & m, (d >> 8) & m, wu), wv);
  return rb | (ga << 8);
#endif
}

inline std::uint32_t sample_bilinear(const TextureLevel& level, float tu, float tv) {
  return fetch_bilinear(level, texel_tap(level, tu, tv));
}

#if defined(__SSE2__)
// texel_tap of the four points (u + du * x, v + dv * x), x = x0 .. x0 + 3: the same float
// operations lane by lane, so the same taps.
inline void texel_taps4(const TextureLevel& level, float u, float du, float v, float dv, int x0, TexelTap taps[4]) {
  const __m128 x = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(x0), _mm_set_epi32(3, 2, 1, 0)));
  const __m128 half = _mm_set1_ps(0.5f), zero = _mm_setzero_ps(), scale = _mm_set1_ps(256.f);
  auto axis = [&](float a, float da, int size, __m128i* i, __m128i* wt) {
    const __m128 t = _mm_add_ps(_mm_set1_ps(a), _mm_mul_ps(_mm_set1_ps(da), x));
    const __m128 f = _mm_min_ps(_mm_max_ps(_mm_sub_ps(t, half), zero), _mm_set1_ps(static_cast<float>(size) - 1.001f));
    *i = _mm_cvttps_epi32(f);
    *wt = _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(f, _mm_cvtepi32_ps(*i)), scale));
  };
  __m128i iu, wu, iv, wv;
  axis(u, du, level.width, &iu, &wu);
  axis(v, dv, level.height, &iv, &wv);
  alignas(16) int a[4][4];
  _mm_store_si128(reinterpret_cast<__m128i*>(a[0]), iu);
  _mm_store_si128(reinterpret_cast<__m128i*>(a[1]), iv);
  _mm_store_si128(reinterpret_cast<__m128i*>(a[2]), wu);
  _mm_store_si128(reinterpret_cast<__m128i*>(a[3]), wv);
  for (int k = 0; k < 4; ++k)
    taps[k] = {a[0][k], a[1][k], static_cast<std::uint32_t>(a[2][k]), static_cast<std::uint32_t>(a[3][k])};
}
#endif

// floor(log2(x)) for x >= 1 from the float's exponent bits.
inline int floor_log2(float x) {
  std::uint32_t bits;
  std::memcpy(&bits, &x, 4);
  return static_cast<int>((bits >> 23) & 0xffu) - 127;
}

struct FaceSampler {
  const TextureLevel* levels;
  int nlevels;
  int ua, va;
  float u0, v0;
  float su[16], sv[16];  // signed texels per metre per level
  float lod_k;           // level-0 texels per (metre of distance / pixel) : texels_per_m / f
};

}  // namespace

Renderer::Renderer(const CameraModel& lens, std::shared_ptr<const Scene> scene, double optics_blur_px,
                   int room_subsampling)
    : lens_(lens),
      rays_(lens),
      scene_(std::move(scene)),
      footprint_scale_(static_cast<float>(std::sqrt(1.0 + 12.0 * optics_blur_px * optics_blur_px))) {
  if (room_subsampling != 1 && room_subsampling != 2) throw std::invalid_argument("room_subsampling must be 1 or 2");
  const int w = lens_.width(), h = lens_.height();
  room_.width = (w + room_subsampling - 1) / room_subsampling;
  room_.height = (h + room_subsampling - 1) / room_subsampling;
  // Raster pixel (i, j) sits where cv::resize (INTER_LINEAR) puts it in the image:
  // x = (i + 0.5) * w / room_width - 0.5 (the identity for subsampling 1).
  const double sx = static_cast<double>(w) / room_.width, sy = static_cast<double>(h) / room_.height;
  room_.pixel_size = static_cast<float>(std::sqrt(sx * sy));
  auto ray_at = [&](double i, double j) {
    const Eigen::Vector2d n = undistort_pixel(lens_, Eigen::Vector2d((i + 0.5) * sx - 0.5, (j + 0.5) * sy - 0.5));
    return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
  };
  // Exact rays through the block corners (raster coordinates multiples of kBlock; the last
  // ones may lie just outside the image, which the lens model handles).
  room_.blocks_x = (room_.width + kBlock - 1) / kBlock;
  room_.blocks_y = (room_.height + kBlock - 1) / kBlock;
  room_.grid_rays.resize(3 * static_cast<std::size_t>(room_.blocks_x + 1) * (room_.blocks_y + 1));
  for (int j = 0; j <= room_.blocks_y; ++j)
    for (int i = 0; i <= room_.blocks_x; ++i) {
      const Eigen::Vector3d d = ray_at(i * kBlock, j * kBlock);
      const std::size_t k = 3 * (static_cast<std::size_t>(j) * (room_.blocks_x + 1) + i);
      room_.grid_rays[k] = static_cast<float>(d.x());
      room_.grid_rays[k + 1] = static_cast<float>(d.y());
      room_.grid_rays[k + 2] = static_cast<float>(d.z());
    }
  if (room_subsampling > 1) {
    const std::size_t n = static_cast<std::size_t>(room_.width) * room_.height;
    room_.x.resize(n);
    room_.y.resize(n);
    room_.z.resize(n);
    for (int j = 0; j < room_.height; ++j)
      for (int i = 0; i < room_.width; ++i) {
        const Eigen::Vector3d d = ray_at(i, j);
        const std::size_t k = static_cast<std::size_t>(j) * room_.width + i;
        room_.x[k] = static_cast<float>(d.x());
        room_.y[k] = static_cast<float>(d.y());
        room_.z[k] = static_cast<float>(d.z());
      }
  }
}

void Renderer::render(const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr, std::vector<float>* depth) const {
  bgr->create(lens_.height(), lens_.width(), CV_8UC3);
  depth->assign(static_cast<std::size_t>(lens_.width()) * lens_.height(), std::numeric_limits<float>::infinity());
  if (room_.x.empty()) {
    render_room(world_from_camera, bgr);
  } else {
    cv::Mat room(room_.height, room_.width, CV_8UC3);
    render_room(world_from_camera, &room);
    if (2 * room.cols == bgr->cols && 2 * room.rows == bgr->rows) {
      upsample_2x_bgr(room, bgr);  // cv::resize's result, faster
    } else {
      cv::resize(room, *bgr, bgr->size(), 0, 0, cv::INTER_LINEAR);
    }
  }
  for (const SceneMarker& m : scene_->markers()) render_marker(m, world_from_camera, bgr, depth->data());
  for (const Occluder& o : scene_->occluders()) render_occluder(o, world_from_camera, bgr, depth->data());
}

namespace {

// Where one ray leaves the room: face, distance, face coordinates (metres) and the pixel's
// footprint on the face in level-0 texels.
struct RoomHit {
  int face;
  float t, u, v, footprint;
};

inline RoomHit cast_room(const float d[3], const Eigen::Vector3f& o, const Eigen::Vector3f& lo,
                         const Eigen::Vector3f& hi, const FaceSampler* fs) {
  // Distance to the face the ray leaves through on each axis (+inf when parallel).
  const float ad0 = std::abs(d[0]), ad1 = std::abs(d[1]), ad2 = std::abs(d[2]);
  const float t0 = (d[0] >= 0.f ? hi[0] - o[0] : o[0] - lo[0]) / ad0;
  const float t1 = (d[1] >= 0.f ? hi[1] - o[1] : o[1] - lo[1]) / ad1;
  const float t2 = (d[2] >= 0.f ? hi[2] - o[2] : o[2] - lo[2]) / ad2;
  RoomHit h;
  float along;
  if (t0 <= t1 && t0 <= t2) {
    h.face = d[0] >= 0.f ? 1 : 0;
    h.t = t0;
    along = ad0;
  } else if (t1 <= t2) {
    h.face = d[1] >= 0.f ? 3 : 2;
    h.t = t1;
    along = ad1;
  } else {
    h.face = d[2] >= 0.f ? 5 : 4;
    h.t = t2;
    along = ad2;
  }
  const FaceSampler& s = fs[h.face];
  h.u = o[s.ua] + h.t * d[s.ua];
  h.v = o[s.va] + h.t * d[s.va];
  // Footprint of the pixel on the face: distance / (f cos(incidence)), in texels.
  h.footprint = h.t * s.lod_k / along;
  return h;
}

inline int mip_level(float footprint, int nlevels) {
  const int level = footprint > 1.f ? floor_log2(footprint) : 0;
  return std::min(level, nlevels - 1);
}

inline void store(std::uint8_t* px, std::uint32_t c) {
  px[0] = static_cast<std::uint8_t>(c);
  px[1] = static_cast<std::uint8_t>(c >> 8);
  px[2] = static_cast<std::uint8_t>(c >> 16);
}

// Ray -> sheet (cell space) homography of one marker and what the footprint test needs.
struct SheetHomography {
  Eigen::RowVector3f Hx, Hy, Hw;
  float neg_oz, inv_fx, inv_fy;
  float half_box;  // half the area-sampling box per unit of footprint
  float lo, hi;    // sheet bounds in cell space
};

// Where a pixel's ray meets the sheet: distance, cell-space centre and half extents of the
// pixel's sampling box.
struct SheetHit {
  float t, cx, cy, hx, hy;
};

// The pixel's hit on the sheet, false when its ray misses the front of the sheet, another
// surface in the depth buffer is nearer, or its sampling box lies off the sheet.
inline bool hit_sheet(const SheetHomography& m, float r0, float r1, float r2, float depth, SheetHit* hit) {
  const float den = m.Hw[0] * r0 + m.Hw[1] * r1 + m.Hw[2] * r2;
  if (den >= -1e-6f) return false;  // ray misses the front of the sheet
  const float t = m.neg_oz / den;
  if (t > depth * 1.0005f + 1e-3f) return false;  // another marker is in front
  const float inv = 1.f / den;
  const float cx = (m.Hx[0] * r0 + m.Hx[1] * r1 + m.Hx[2] * r2) * inv;
  const float cy = (m.Hy[0] * r0 + m.Hy[1] * r1 + m.Hy[2] * r2) * inv;
  // Footprint of the pixel in cells: derivative of the homography along the image axes,
  // d r' / d px ~ (1/fx, 0, 0) for r' = r / r.z (homographies ignore the ray's scale).
  const float sx = r2 * inv;
  const float dcx_dx = (m.Hx[0] - cx * m.Hw[0]) * sx * m.inv_fx, dcx_dy = (m.Hx[1] - cx * m.Hw[1]) * sx * m.inv_fy;
  const float dcy_dx = (m.Hy[0] - cy * m.Hw[0]) * sx * m.inv_fx, dcy_dy = (m.Hy[1] - cy * m.Hw[1]) * sx * m.inv_fy;
  const float hx = m.half_box * (std::abs(dcx_dx) + std::abs(dcx_dy));
  const float hy = m.half_box * (std::abs(dcy_dx) + std::abs(dcy_dy));
  if (cx + hx <= m.lo || cx - hx >= m.hi || cy + hy <= m.lo || cy - hy >= m.hi) return false;
  *hit = {t, cx, cy, hx, hy};
  return true;
}

// Area-samples the sheet over the pixel's box and blends it by coverage over what lies behind.
inline void shade_marker_pixel(const SceneMarker& marker, const Eigen::Vector3f& tint, const SheetHit& hit,
                               std::uint8_t* px, float* depth) {
  const MarkerTexture& tex = *marker.texture;
  const float lo = tex.sheet_lo(), hi = tex.sheet_hi();
  const int grid = tex.grid_cells();
  const float bx0 = hit.cx - hit.hx, bx1 = hit.cx + hit.hx, by0 = hit.cy - hit.hy, by1 = hit.cy + hit.hy;
  float albedo, coverage;
  const int ix0 = static_cast<int>(bx0), ix1 = static_cast<int>(bx1);
  const int iy0 = static_cast<int>(by0), iy1 = static_cast<int>(by1);
  if (ix0 == ix1 && iy0 == iy1 && bx0 >= lo && bx1 <= hi && by0 >= lo && by1 <= hi && ix0 >= 0 && ix0 < grid &&
      iy0 >= 0 && iy0 < grid) {
    albedo = tex.cell_albedo(ix0, iy0);  // the footprint lies inside one cell
    coverage = 1.f;
  } else {
    albedo = tex.box_mean(bx0, bx1, by0, by1, &coverage);
    if (coverage <= 0.f) return;
  }
  const float e = marker.e0 + marker.ex * hit.cx + marker.ey * hit.cy;
  const float v = albedo * e;
  for (int ch = 0; ch < 3; ++ch) {
    const float value = std::min(v * tint[ch], 255.f);
    px[ch] = static_cast<std::uint8_t>(coverage * value + (1.f - coverage) * px[ch] + 0.5f);
  }
  if (coverage > 0.5f) *depth = hit.t;
}

// An occluder box relative to the camera centre, and the camera's rotation.
struct BoxSlabs {
  Eigen::Matrix3f R;
  Eigen::Vector3f lo, hi;
};

// Slab test of one ray (optical frame): entry distance and face, false when the ray misses the
// box, enters it behind the camera, or something nearer is in the depth buffer.
inline bool enter_box(const BoxSlabs& b, float x, float y, float z, float depth, float* t_enter, int* face_entered) {
  float t0 = -1e30f, t1 = 1e30f;
  int face = -1;
  for (int a = 0; a < 3; ++a) {
    const float d = b.R(a, 0) * x + b.R(a, 1) * y + b.R(a, 2) * z;
    if (std::abs(d) < 1e-9f) {
      if (b.lo[a] > 0.f || b.hi[a] < 0.f) return false;  // parallel to the slab and outside it
      continue;
    }
    const float inv = 1.f / d;
    float ta = b.lo[a] * inv, tb = b.hi[a] * inv;
    int fa = 2 * a;
    if (ta > tb) {
      std::swap(ta, tb);
      fa = 2 * a + 1;
    }
    if (ta > t0) {
      t0 = ta;
      face = fa;
    }
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t0 <= 0.f || t0 >= depth) return false;
  *t_enter = t0;
  *face_entered = face;
  return true;
}

#if defined(__SSE2__)
inline __m128 select_ps(__m128 mask, __m128 a, __m128 b) { return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b)); }
inline __m128 abs_ps(__m128 v) { return _mm_andnot_ps(_mm_set1_ps(-0.f), v); }
inline __m128 dot_ps(const float* c, __m128 x, __m128 y, __m128 z) {
  return _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_set1_ps(c[0]), x), _mm_mul_ps(_mm_set1_ps(c[1]), y)),
                    _mm_mul_ps(_mm_set1_ps(c[2]), z));
}

struct SheetHit4 {
  alignas(16) float t[4], cx[4], cy[4], hx[4], hy[4];
};

// hit_sheet for four consecutive pixels: the same operations in the same order on each lane
// (so the same floats); returns the mask of the lanes that hit.
inline int hit_sheet4(const SheetHomography& m, const float* rx, const float* ry, const float* rz, const float* depth,
                      SheetHit4* hit) {
  const __m128 r0 = _mm_loadu_ps(rx), r1 = _mm_loadu_ps(ry), r2 = _mm_loadu_ps(rz);
  const __m128 den = dot_ps(m.Hw.data(), r0, r1, r2);
  __m128 ok = _mm_cmpnge_ps(den, _mm_set1_ps(-1e-6f));
  const __m128 t = _mm_div_ps(_mm_set1_ps(m.neg_oz), den);
  ok = _mm_and_ps(ok, _mm_cmpngt_ps(t, _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(depth), _mm_set1_ps(1.0005f)), _mm_set1_ps(1e-3f))));
  if (!_mm_movemask_ps(ok)) return 0;
  const __m128 inv = _mm_div_ps(_mm_set1_ps(1.f), den);
  const __m128 cx = _mm_mul_ps(dot_ps(m.Hx.data(), r0, r1, r2), inv);
  const __m128 cy = _mm_mul_ps(dot_ps(m.Hy.data(), r0, r1, r2), inv);
  const __m128 sx = _mm_mul_ps(r2, inv);
  auto slope = [&](float h, __m128 c, float w, float inv_f) {
    return _mm_mul_ps(_mm_mul_ps(_mm_sub_ps(_mm_set1_ps(h), _mm_mul_ps(c, _mm_set1_ps(w))), sx), _mm_set1_ps(inv_f));
  };
  const __m128 half_box = _mm_set1_ps(m.half_box);
  const __m128 hx = _mm_mul_ps(half_box, _mm_add_ps(abs_ps(slope(m.Hx[0], cx, m.Hw[0], m.inv_fx)),
                                                    abs_ps(slope(m.Hx[1], cx, m.Hw[1], m.inv_fy))));
  const __m128 hy = _mm_mul_ps(half_box, _mm_add_ps(abs_ps(slope(m.Hy[0], cy, m.Hw[0], m.inv_fx)),
                                                    abs_ps(slope(m.Hy[1], cy, m.Hw[1], m.inv_fy))));
  const __m128 lo = _mm_set1_ps(m.lo), hi = _mm_set1_ps(m.hi);
  ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpnle_ps(_mm_add_ps(cx, hx), lo), _mm_cmpnge_ps(_mm_sub_ps(cx, hx), hi)));
  ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpnle_ps(_mm_add_ps(cy, hy), lo), _mm_cmpnge_ps(_mm_sub_ps(cy, hy), hi)));
  _mm_store_ps(hit->t, t);
  _mm_store_ps(hit->cx, cx);
  _mm_store_ps(hit->cy, cy);
  _mm_store_ps(hit->hx, hx);
  _mm_store_ps(hit->hy, hy);
  return _mm_movemask_ps(ok);
}

// enter_box for four consecutive pixels, lane by lane the same operations; returns the mask
// of the lanes that enter the box in front of what the depth buffer holds.
inline int enter_box4(const BoxSlabs& b, const float* rx, const float* ry, const float* rz, const float* depth,
                      float t_enter[4], int face_entered[4]) {
  const __m128 x = _mm_loadu_ps(rx), y = _mm_loadu_ps(ry), z = _mm_loadu_ps(rz);
  __m128 t0 = _mm_set1_ps(-1e30f), t1 = _mm_set1_ps(1e30f), miss = _mm_setzero_ps();
  __m128i face = _mm_set1_epi32(-1);
  for (int a = 0; a < 3; ++a) {
    const float row[3] = {b.R(a, 0), b.R(a, 1), b.R(a, 2)};
    const __m128 d = dot_ps(row, x, y, z);
    const __m128 parallel = _mm_cmplt_ps(abs_ps(d), _mm_set1_ps(1e-9f));
    if (b.lo[a] > 0.f || b.hi[a] < 0.f) miss = _mm_or_ps(miss, parallel);
    const __m128 inv = _mm_div_ps(_mm_set1_ps(1.f), d);
    const __m128 ta = _mm_mul_ps(_mm_set1_ps(b.lo[a]), inv), tb = _mm_mul_ps(_mm_set1_ps(b.hi[a]), inv);
    const __m128 swap = _mm_cmpgt_ps(ta, tb);
    const __m128 near = select_ps(swap, tb, ta), far = select_ps(swap, ta, tb);
    const __m128i fa = _mm_sub_epi32(_mm_set1_epi32(2 * a), _mm_castps_si128(swap));  // swap lanes are -1
    const __m128 enter = _mm_andnot_ps(parallel, _mm_cmpgt_ps(near, t0));
    t0 = select_ps(enter, near, t0);
    face = _mm_castps_si128(select_ps(enter, _mm_castsi128_ps(fa), _mm_castsi128_ps(face)));
    t1 = select_ps(_mm_andnot_ps(parallel, _mm_cmplt_ps(far, t1)), far, t1);
  }
  __m128 reject = _mm_or_ps(miss, _mm_cmpgt_ps(t0, t1));
  reject = _mm_or_ps(reject, _mm_or_ps(_mm_cmple_ps(t0, _mm_setzero_ps()), _mm_cmpge_ps(t0, _mm_loadu_ps(depth))));
  _mm_storeu_ps(t_enter, t0);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(face_entered), face);
  return _mm_movemask_ps(reject) ^ 0xf;
}
#endif

}  // namespace

void Renderer::render_room(const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr) const {
  const Eigen::Matrix3f R = world_from_camera.linear().cast<float>();
  const Eigen::Vector3f o = world_from_camera.translation().cast<float>();
  const Eigen::Vector3f lo = scene_->options().room_lo.cast<float>();
  const Eigen::Vector3f hi = scene_->options().room_hi.cast<float>();
  // Raster pixels per radian: the image's, divided by the raster's pixel size.
  const float f_inv = static_cast<float>(room_.pixel_size / std::sqrt(lens_.fx() * lens_.fy()));

  FaceSampler fs[6];
  for (int f = 0; f < 6; ++f) {
    const RoomFace& face = scene_->faces()[f];
    FaceSampler& s = fs[f];
    s.levels = face.texture.levels.data();
    s.nlevels = std::min<int>(static_cast<int>(face.texture.levels.size()), 16);
    s.ua = face.u_axis;
    s.va = face.v_axis;
    s.u0 = static_cast<float>(face.u_origin);
    s.v0 = static_cast<float>(face.v_origin);
    for (int l = 0; l < s.nlevels; ++l) {
      s.su[l] = static_cast<float>(face.u_sign) * face.texture.levels[l].texels_per_m_u;
      s.sv[l] = static_cast<float>(face.v_sign) * face.texture.levels[l].texels_per_m_v;
    }
    s.lod_k = face.texture.levels[0].texels_per_m_u * f_inv;
  }
  auto world_dir = [&R](float x, float y, float z, float d[3]) {
    d[0] = R(0, 0) * x + R(0, 1) * y + R(0, 2) * z;
    d[1] = R(1, 0) * x + R(1, 1) * y + R(1, 2) * z;
    d[2] = R(2, 0) * x + R(2, 1) * y + R(2, 2) * z;
  };

  // Exact hits on the block-corner grid.
  const int gw = room_.blocks_x + 1, gh = room_.blocks_y + 1;
  std::vector<RoomHit> grid(static_cast<std::size_t>(gw) * gh);
  for (int j = 0; j < gh; ++j)
    for (int i = 0; i < gw; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * gw + i;
      float d[3];
      world_dir(room_.grid_rays[3 * k], room_.grid_rays[3 * k + 1], room_.grid_rays[3 * k + 2], d);
      grid[k] = cast_room(d, o, lo, hi, fs);
    }

  const int w = room_.width, h = room_.height;
  const float* rx = room_.x.empty() ? rays_.x() : room_.x.data();
  const float* ry = room_.y.empty() ? rays_.y() : room_.y.data();
  const float* rz = room_.z.empty() ? rays_.z() : room_.z.data();
  constexpr float kInvB = 1.f / kBlock;
  for (int by = 0; by < room_.blocks_y; ++by) {
    const int y0 = by * kBlock, y1 = std::min(y0 + kBlock, h);
    for (int bx = 0; bx < room_.blocks_x; ++bx) {
      const int x0 = bx * kBlock, x1 = std::min(x0 + kBlock, w);
      const RoomHit& c00 = grid[static_cast<std::size_t>(by) * gw + bx];
      const RoomHit& c10 = grid[static_cast<std::size_t>(by) * gw + bx + 1];
      const RoomHit& c01 = grid[static_cast<std::size_t>(by + 1) * gw + bx];
      const RoomHit& c11 = grid[static_cast<std::size_t>(by + 1) * gw + bx + 1];
      if (c00.face == c10.face && c00.face == c01.face && c00.face == c11.face) {
        // The whole block sees one face: the ray -> face map is smooth there, so texture
        // coordinates and distance are interpolated bilinearly from the corners, and the
        // block uses one mip level.
        const FaceSampler& s = fs[c00.face];
        const int level = mip_level(0.25f * (c00.footprint + c10.footprint + c01.footprint + c11.footprint), s.nlevels);
        const TextureLevel& tex = s.levels[level];
        const float su = s.su[level], sv = s.sv[level];
        auto tu = [&](const RoomHit& c) { return (c.u - s.u0) * su; };
        auto tv = [&](const RoomHit& c) { return (c.v - s.v0) * sv; };
        const float u00 = tu(c00), u10 = tu(c10), u01 = tu(c01), u11 = tu(c11);
        const float v00 = tv(c00), v10 = tv(c10), v01 = tv(c01), v11 = tv(c11);
        for (int y = y0; y < y1; ++y) {
          const float fy = (y - y0) * kInvB;
          const float ul = u00 + (u01 - u00) * fy, ur = u10 + (u11 - u10) * fy;
          const float vl = v00 + (v01 - v00) * fy, vr = v10 + (v11 - v10) * fy;
          const float du = (ur - ul) * kInvB, dv = (vr - vl) * kInvB;
          std::uint8_t* out = bgr->ptr<std::uint8_t>(y) + 3 * x0;
          // 4-byte stores: the spare byte lands on the next pixel, written after this one
          // (except at the row's end, hence the last pixel's 3-byte store).
          const int n = x1 - x0 - (x1 == w ? 1 : 0);
          int x = 0;
#if defined(__SSE2__)
          for (; x + 4 <= n; x += 4) {
            TexelTap taps[4];
            texel_taps4(tex, ul, du, vl, dv, x, taps);
            for (int k = 0; k < 4; ++k) {
              const std::uint32_t c = fetch_bilinear(tex, taps[k]);
              std::memcpy(out + 3 * (x + k), &c, 4);
            }
          }
#endif
          for (; x < n; ++x) {
            const std::uint32_t c = sample_bilinear(tex, ul + du * x, vl + dv * x);
            std::memcpy(out + 3 * x, &c, 4);
          }
          if (n < x1 - x0) store(out + 3 * n, sample_bilinear(tex, ul + du * n, vl + dv * n));
        }
        continue;
      }
      // A face boundary crosses the block: exact per-pixel casts.
      for (int y = y0; y < y1; ++y) {
        std::uint8_t* out = bgr->ptr<std::uint8_t>(y);
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          float d[3];
          world_dir(rx[i], ry[i], rz[i], d);
          const RoomHit hit = cast_room(d, o, lo, hi, fs);
          const FaceSampler& s = fs[hit.face];
          const int level = mip_level(hit.footprint, s.nlevels);
          store(out + 3 * x, sample_bilinear(s.levels[level], (hit.u - s.u0) * s.su[level], (hit.v - s.v0) * s.sv[level]));
        }
      }
    }
  }
}

float Renderer::distance(const Eigen::Isometry3d& world_from_camera, int col, int row,
                         const std::vector<float>& depth) const {
  const float object = depth[static_cast<std::size_t>(row) * lens_.width() + col];
  if (std::isfinite(object)) return object;
  // The room: the ray leaves the box through its nearest face.
  const Eigen::Vector3d d = world_from_camera.linear() * rays_.ray(col, row);
  const Eigen::Vector3d o = world_from_camera.translation();
  double t = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0) t = std::min(t, (scene_->options().room_hi[a] - o[a]) / d[a]);
    if (d[a] < 0) t = std::min(t, (scene_->options().room_lo[a] - o[a]) / d[a]);
  }
  return static_cast<float>(t);
}

bool Renderer::image_bounds(const std::vector<Eigen::Vector3d>& world_points, const Eigen::Isometry3d& world_from_camera,
                            int* x0, int* y0, int* x1, int* y1) const {
  const int w = lens_.width(), h = lens_.height();
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  double nx0 = 1e30, ny0 = 1e30, nx1 = -1e30, ny1 = -1e30;
  bool all_front = true, any_front = false;
  for (const Eigen::Vector3d& pw : world_points) {
    const Eigen::Vector3d p = camera_from_world * pw;
    if (p.z() < 0.02) {
      all_front = false;
      continue;
    }
    any_front = true;
    nx0 = std::min(nx0, p.x() / p.z());
    nx1 = std::max(nx1, p.x() / p.z());
    ny0 = std::min(ny0, p.y() / p.z());
    ny1 = std::max(ny1, p.y() / p.z());
  }
  if (!any_front) return false;
  if (!all_front) {
    *x0 = 0, *y0 = 0, *x1 = w, *y1 = h;
    return true;
  }
  // Pinhole bounds widened by the lens' largest distortion shift (a few pixels for Bebop2),
  // computed in the undistorted domain so that far off-image points cannot fold back.
  const double margin = 3.0 + 0.02 * std::max(w, h) * (lens_.has_distortion() ? 1.0 : 0.0);
  const double px0 = lens_.fx() * nx0 + lens_.cx() - margin, px1 = lens_.fx() * nx1 + lens_.cx() + margin;
  const double py0 = lens_.fy() * ny0 + lens_.cy() - margin, py1 = lens_.fy() * ny1 + lens_.cy() + margin;
  *x0 = static_cast<int>(std::clamp(std::floor(px0), 0.0, static_cast<double>(w)));
  *x1 = static_cast<int>(std::clamp(std::ceil(px1), 0.0, static_cast<double>(w)));
  *y0 = static_cast<int>(std::clamp(std::floor(py0), 0.0, static_cast<double>(h)));
  *y1 = static_cast<int>(std::clamp(std::ceil(py1), 0.0, static_cast<double>(h)));
  return *x1 > *x0 && *y1 > *y0;
}

void Renderer::render_marker(const SceneMarker& marker, const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr,
                             float* depth) const {
  const MarkerTexture& tex = *marker.texture;
  const Eigen::Isometry3d marker_from_camera = marker.world_from_marker.inverse() * world_from_camera;
  const Eigen::Vector3d o = marker_from_camera.translation();
  if (o.z() <= 1e-4) return;  // seen from behind or edge-on: the back of the sheet is not drawn
  const double hs = tex.sheet_half_width();
  std::vector<Eigen::Vector3d> sheet;
  for (double su : {-1.0, 1.0})
    for (double sv : {-1.0, 1.0}) sheet.push_back(marker.world_from_marker * Eigen::Vector3d(su * hs, sv * hs, 0.0));
  int x0, y0, x1, y1;
  if (!image_bounds(sheet, world_from_camera, &x0, &y0, &x1, &y1)) return;

  // Ray r (optical frame) -> cell space: a homography. With rows R1, R2, R3 of the rotation
  // marker_from_camera, the hit is u = (o.x R3 - o.z R1).r / R3.r, v likewise, and the
  // distance along the unit ray is -o.z / R3.r.
  const Eigen::Matrix3d R = marker_from_camera.linear();
  const Eigen::RowVector3d hw = R.row(2);
  const Eigen::RowVector3d hu = o.x() * R.row(2) - o.z() * R.row(0);
  const Eigen::RowVector3d hv = o.y() * R.row(2) - o.z() * R.row(1);
  const double ic = tex.cell_scale();
  const double origin_cells = tex.to_cell_x(0.f);  // centre of the marker in cell space
  SheetHomography m;
  m.Hx = (ic * hu + origin_cells * hw).cast<float>();
  m.Hy = (origin_cells * hw - ic * hv).cast<float>();
  m.Hw = hw.cast<float>();
  m.neg_oz = static_cast<float>(-o.z());
  m.inv_fx = static_cast<float>(1.0 / lens_.fx());
  m.inv_fy = static_cast<float>(1.0 / lens_.fy());
  m.half_box = 0.5f * footprint_scale_;
  m.lo = tex.sheet_lo();
  m.hi = tex.sheet_hi();
  const Eigen::Vector3f tint = scene_->lighting().tint_bgr * 255.f;

  const int w = lens_.width();
  const float* rx = rays_.x();
  const float* ry = rays_.y();
  const float* rz = rays_.z();
  for (int row = y0; row < y1; ++row) {
    std::uint8_t* out = bgr->ptr<std::uint8_t>(row);
    const std::size_t row_start = static_cast<std::size_t>(row) * w;
    int col = x0;
#if defined(__SSE2__)
    // Four pixels at a time up to the footprint test, with the scalar path's operations in its
    // order (so the same floats); most pixels of the bounding box miss the sheet there.
    for (; col + 4 <= x1; col += 4) {
      const std::size_t i = row_start + col;
      SheetHit4 hits;
      int mask = hit_sheet4(m, rx + i, ry + i, rz + i, depth + i, &hits);
      while (mask) {
        const int lane = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        const SheetHit hit{hits.t[lane], hits.cx[lane], hits.cy[lane], hits.hx[lane], hits.hy[lane]};
        shade_marker_pixel(marker, tint, hit, out + 3 * (col + lane), depth + i + lane);
      }
    }
#endif
    for (; col < x1; ++col) {
      const std::size_t i = row_start + col;
      SheetHit hit;
      if (hit_sheet(m, rx[i], ry[i], rz[i], depth[i], &hit)) shade_marker_pixel(marker, tint, hit, out + 3 * col, depth + i);
    }
  }
}

void Renderer::render_occluder(const Occluder& occ, const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr,
                               float* depth) const {
  std::vector<Eigen::Vector3d> corners;
  for (int k = 0; k < 8; ++k)
    corners.emplace_back(k & 1 ? occ.hi.x() : occ.lo.x(), k & 2 ? occ.hi.y() : occ.lo.y(), k & 4 ? occ.hi.z() : occ.lo.z());
  int x0, y0, x1, y1;
  if (!image_bounds(corners, world_from_camera, &x0, &y0, &x1, &y1)) return;
  // Slab test in float, the box relative to the camera centre (Occluder::intersect's logic).
  BoxSlabs box;
  box.R = world_from_camera.linear().cast<float>();
  box.lo = (occ.lo - world_from_camera.translation()).cast<float>();
  box.hi = (occ.hi - world_from_camera.translation()).cast<float>();
  std::uint8_t colour[6][3];
  for (int f = 0; f < 6; ++f)
    for (int ch = 0; ch < 3; ++ch) colour[f][ch] = static_cast<std::uint8_t>(std::min(occ.face_bgr[f][ch], 255.f));
  const int w = lens_.width();
  const float* rx = rays_.x();
  const float* ry = rays_.y();
  const float* rz = rays_.z();
  for (int row = y0; row < y1; ++row) {
    std::uint8_t* out = bgr->ptr<std::uint8_t>(row);
    const std::size_t row_start = static_cast<std::size_t>(row) * w;
    int col = x0;
#if defined(__SSE2__)
    for (; col + 4 <= x1; col += 4) {
      const std::size_t i = row_start + col;
      float t0[4];
      int face[4];
      int mask = enter_box4(box, rx + i, ry + i, rz + i, depth + i, t0, face);
      while (mask) {
        const int lane = __builtin_ctz(static_cast<unsigned>(mask));
        mask &= mask - 1;
        std::memcpy(out + 3 * (col + lane), colour[face[lane]], 3);
        depth[i + lane] = t0[lane];
      }
    }
#endif
    for (; col < x1; ++col) {
      const std::size_t i = row_start + col;
      float t0;
      int face;
      if (!enter_box(box, rx[i], ry[i], rz[i], depth[i], &t0, &face)) continue;
      std::memcpy(out + 3 * col, colour[face], 3);
      depth[i] = t0;
    }
  }
}

}  // namespace yolotag::sim
