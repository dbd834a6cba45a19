#include "renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace yolotag::sim {
namespace {

// Bilinear fetch of a BGRA8 texel grid, two channels per 32-bit lane pair at once
// (blue/red in one word, green/alpha in the other; 8-bit weights keep every lane < 2^16).
inline std::uint32_t lerp_lanes(std::uint32_t a, std::uint32_t b, std::uint32_t w) {
  return ((a * (256u - w) + b * w) >> 8) & 0x00ff00ffu;
}

inline std::uint32_t sample_bilinear(const TextureLevel& level, float tu, float tv) {
  const int w = level.width, h = level.height;
  float fu = std::clamp(tu - 0.5f, 0.f, static_cast<float>(w) - 1.001f);
  float fv = std::clamp(tv - 0.5f, 0.f, static_cast<float>(h) - 1.001f);
  const int iu = static_cast<int>(fu), iv = static_cast<int>(fv);
  const std::uint32_t wu = static_cast<std::uint32_t>((fu - iu) * 256.f);
  const std::uint32_t wv = static_cast<std::uint32_t>((fv - iv) * 256.f);
  const std::uint32_t* p = level.texels.data() + static_cast<std::size_t>(iv) * w + iu;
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
    cv::resize(room, *bgr, bgr->size(), 0, 0, cv::INTER_LINEAR);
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
          for (int x = 0; x < n; ++x) {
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
  const Eigen::RowVector3f Hx = (ic * hu + origin_cells * hw).cast<float>();
  const Eigen::RowVector3f Hy = (origin_cells * hw - ic * hv).cast<float>();
  const Eigen::RowVector3f Hw = hw.cast<float>();
  const float neg_oz = static_cast<float>(-o.z());
  const float inv_fx = static_cast<float>(1.0 / lens_.fx()), inv_fy = static_cast<float>(1.0 / lens_.fy());
  const float lo = tex.sheet_lo(), hi = tex.sheet_hi();
  const int grid = tex.grid_cells();
  const Eigen::Vector3f tint = scene_->lighting().tint_bgr * 255.f;

  const int w = lens_.width();
  const float* rx = rays_.x();
  const float* ry = rays_.y();
  const float* rz = rays_.z();
  for (int row = y0; row < y1; ++row) {
    std::uint8_t* out = bgr->ptr<std::uint8_t>(row);
    for (int col = x0; col < x1; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * w + col;
      const float r0 = rx[i], r1 = ry[i], r2 = rz[i];
      const float den = Hw[0] * r0 + Hw[1] * r1 + Hw[2] * r2;
      if (den >= -1e-6f) continue;  // ray misses the front of the sheet
      const float t = neg_oz / den;
      if (t > depth[i] * 1.0005f + 1e-3f) continue;  // another marker is in front
      const float inv = 1.f / den;
      const float cx = (Hx[0] * r0 + Hx[1] * r1 + Hx[2] * r2) * inv;
      const float cy = (Hy[0] * r0 + Hy[1] * r1 + Hy[2] * r2) * inv;
      // Footprint of the pixel in cells: derivative of the homography along the image axes,
      // d r' / d px ~ (1/fx, 0, 0) for r' = r / r.z (homographies ignore the ray's scale).
      const float sx = r2 * inv;
      const float dcx_dx = (Hx[0] - cx * Hw[0]) * sx * inv_fx, dcx_dy = (Hx[1] - cx * Hw[1]) * sx * inv_fy;
      const float dcy_dx = (Hy[0] - cy * Hw[0]) * sx * inv_fx, dcy_dy = (Hy[1] - cy * Hw[1]) * sx * inv_fy;
      const float hx = 0.5f * footprint_scale_ * (std::abs(dcx_dx) + std::abs(dcx_dy));
      const float hy = 0.5f * footprint_scale_ * (std::abs(dcy_dx) + std::abs(dcy_dy));
      const float bx0 = cx - hx, bx1 = cx + hx, by0 = cy - hy, by1 = cy + hy;
      if (bx1 <= lo || bx0 >= hi || by1 <= lo || by0 >= hi) continue;
      float albedo, coverage;
      const int ix0 = static_cast<int>(bx0), ix1 = static_cast<int>(bx1);
      const int iy0 = static_cast<int>(by0), iy1 = static_cast<int>(by1);
      if (ix0 == ix1 && iy0 == iy1 && bx0 >= lo && bx1 <= hi && by0 >= lo && by1 <= hi && ix0 >= 0 &&
          ix0 < grid && iy0 >= 0 && iy0 < grid) {
        albedo = tex.cell_albedo(ix0, iy0);  // the footprint lies inside one cell
        coverage = 1.f;
      } else {
        albedo = tex.box_mean(bx0, bx1, by0, by1, &coverage);
        if (coverage <= 0.f) continue;
      }
      const float e = marker.e0 + marker.ex * cx + marker.ey * cy;
      const float v = albedo * e;
      std::uint8_t* px = out + 3 * col;
      for (int ch = 0; ch < 3; ++ch) {
        const float value = std::min(v * tint[ch], 255.f);
        px[ch] = static_cast<std::uint8_t>(coverage * value + (1.f - coverage) * px[ch] + 0.5f);
      }
      if (coverage > 0.5f) depth[i] = t;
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
  const Eigen::Matrix3f R = world_from_camera.linear().cast<float>();
  const Eigen::Vector3f lo = (occ.lo - world_from_camera.translation()).cast<float>();
  const Eigen::Vector3f hi = (occ.hi - world_from_camera.translation()).cast<float>();
  const int w = lens_.width();
  const float* rx = rays_.x();
  const float* ry = rays_.y();
  const float* rz = rays_.z();
  for (int row = y0; row < y1; ++row) {
    std::uint8_t* out = bgr->ptr<std::uint8_t>(row);
    for (int col = x0; col < x1; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * w + col;
      float t0 = -1e30f, t1 = 1e30f;
      int face = -1;
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        const float d = R(a, 0) * rx[i] + R(a, 1) * ry[i] + R(a, 2) * rz[i];
        if (std::abs(d) < 1e-9f) {
          if (lo[a] > 0.f || hi[a] < 0.f) miss = true;
          continue;
        }
        const float inv = 1.f / d;
        float ta = lo[a] * inv, tb = hi[a] * inv;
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
      if (miss || t0 > t1 || t0 <= 0.f || t0 >= depth[i]) continue;
      for (int ch = 0; ch < 3; ++ch) out[3 * col + ch] = static_cast<std::uint8_t>(std::min(occ.face_bgr[face][ch], 255.f));
      depth[i] = t0;
    }
  }
}

}  // namespace yolotag::sim
