#include "scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "procedural.hpp"
#include "random.hpp"
#include "tag_family.hpp"
#include "yolotag/landmark_map.hpp"

namespace yolotag::sim {
namespace {

struct Albedo {
  Eigen::Vector3f rgb;
  bool emissive = false;
};

// Painted plaster: low-frequency blotches and fine grain around a base colour.
Eigen::Vector3f paint(const Eigen::Vector3f& base, double u, double v, std::uint32_t seed) {
  const float blotch = fbm(u, v, 0.9f, 3, seed) - 0.5f;
  const float grain = fbm(u, v, 0.012f, 2, seed + 11) - 0.5f;
  return base * (1.f + 0.10f * blotch + 0.07f * grain);
}

// Bits shared by every wall: a dark skirting board.
bool skirting(double z, double floor_z) { return z - floor_z < 0.10; }

Albedo wall_albedo(int face, const Eigen::Vector3d& p, const SceneOptions& o, const std::vector<PointLight>&) {
  const std::uint32_t seed = o.texture_seed * 131u + 7u * face;
  const double z = p.z();
  if (skirting(z, o.room_lo.z())) {
    const float g = 0.28f + 0.04f * (fbm(p.x() + p.y(), z, 0.05f, 2, seed + 3) - 0.5f);
    return {{g, g * 0.95f, g * 0.9f}};
  }
  const Eigen::Vector3f paint_warm(0.80f, 0.78f, 0.73f), paint_cool(0.70f, 0.74f, 0.78f);
  switch (face) {
    case 3: {  // the marker wall: warm paint, a cable tray near the ceiling, two sockets
      const double x = p.x();
      if (z > o.room_hi.z() - 0.30 && z < o.room_hi.z() - 0.24) {
        const float s = 0.55f + 0.08f * std::sin(static_cast<float>(x * 180.0));
        return {{s, s, s * 1.02f}};
      }
      for (double sx : {1.15, 4.55}) {
        if (std::abs(x - sx) < 0.045 && std::abs(z - 0.30) < 0.06) {
          const bool slot = std::abs(std::abs(x - sx) - 0.015) < 0.004 && std::abs(z - 0.30) < 0.02;
          return {slot ? Eigen::Vector3f(0.1f, 0.1f, 0.1f) : Eigen::Vector3f(0.86f, 0.85f, 0.80f)};
        }
      }
      return {paint(paint_warm, x, z, seed)};
    }
    case 0: {  // x = lo: a wooden door with a frame
      const double y = p.y();
      const double d0 = o.room_lo.y() + 0.8, d1 = d0 + 0.95;
      if (y > d0 - 0.06 && y < d1 + 0.06 && z < 2.16) {
        if (y < d0 || y > d1 || z > 2.10) return {{0.38f, 0.36f, 0.33f}};
        const float grain = fbm(y * 40.0, z * 1.5, 1.0f, 3, seed + 5);
        const bool handle = std::abs(y - (d1 - 0.08)) < 0.05 && std::abs(z - 1.0) < 0.015;
        if (handle) return {{0.7f, 0.7f, 0.72f}};
        return {{0.46f + 0.10f * grain, 0.30f + 0.07f * grain, 0.17f + 0.05f * grain}};
      }
      return {paint(paint_cool, y, z, seed)};
    }
    case 1: {  // x = hi: a whiteboard with an aluminium frame and a few sticky notes
      const double y = p.y();
      const double b0 = o.room_lo.y() + 1.9, b1 = b0 + 2.4;
      if (y > b0 - 0.03 && y < b1 + 0.03 && z > 0.87 && z < 2.03) {
        if (y < b0 || y > b1 || z < 0.9 || z > 2.0) return {{0.62f, 0.63f, 0.65f}};
        for (int k = 0; k < 5; ++k) {
          const double ny = b0 + 0.3 + 0.42 * k, nz = 1.35 + 0.25 * std::sin(k * 2.1);
          if (std::abs(y - ny) < 0.038 && std::abs(z - nz) < 0.038)
            return {k % 2 ? Eigen::Vector3f(0.95f, 0.85f, 0.30f) : Eigen::Vector3f(0.45f, 0.80f, 0.95f)};
        }
        // Handwriting-like strokes: thin bands along wavy lines.
        const double line = std::fmod(z - 0.9, 0.12);
        const double wave = 0.004 * std::sin(y * 90.0) + 0.06;
        if (std::abs(line - wave) < 0.0025 && fbm(y, z, 0.15f, 2, seed + 9) > 0.55f)
          return {{0.15f, 0.2f, 0.5f}};
        return {{0.92f, 0.92f, 0.93f}};
      }
      return {paint(paint_cool, y, z, seed)};
    }
    default: {  // y = lo: a dark safety net over most of the wall
      const double x = p.x();
      if (z < o.room_hi.z() - 0.2) {
        const double mx = std::fmod(x + 10.0, 0.05), mz = std::fmod(z, 0.05);
        const bool cord = mx < 0.004 || mz < 0.004;
        const float f = 0.9f + 0.2f * fbm(x, z, 0.6f, 2, seed + 1);
        return {cord ? Eigen::Vector3f(0.30f, 0.30f, 0.30f) * f : Eigen::Vector3f(0.11f, 0.11f, 0.12f) * f};
      }
      return {paint(paint_warm, x, z, seed)};
    }
  }
}

Albedo floor_albedo(const Eigen::Vector3d& p, const SceneOptions& o) {
  // Grey foam mats, 0.6 m squares with slightly different shades and dark seams.
  const std::uint32_t seed = o.texture_seed * 131u + 101u;
  const double tile = 0.6;
  const double fx = (p.x() - o.room_lo.x()) / tile, fy = (p.y() - o.room_lo.y()) / tile;
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const double ex = (fx - ix) * tile, ey = (fy - iy) * tile;
  if (ex < 0.003 || ey < 0.003) return {{0.12f, 0.12f, 0.12f}};
  const float shade = 0.27f + 0.06f * lattice_hash(ix, iy, seed);
  const float grain = fbm(p.x(), p.y(), 0.02f, 3, seed + 2) - 0.5f;
  const float mottled = fbm(p.x(), p.y(), 0.35f, 2, seed + 4) - 0.5f;
  const float g = shade * (1.f + 0.25f * grain + 0.15f * mottled);
  return {{g, g * 1.02f, g * 1.06f}};
}

Albedo ceiling_albedo(const Eigen::Vector3d& p, const SceneOptions& o, const std::vector<PointLight>& lights) {
  for (const auto& l : lights)
    if (l.downward && std::abs(p.x() - l.position.x()) < 0.3 && std::abs(p.y() - l.position.y()) < 0.6)
      return {{1.f, 1.f, 1.f}, true};
  const std::uint32_t seed = o.texture_seed * 131u + 202u;
  const double tile = 0.6;
  const double ex = std::fmod(p.x() - o.room_lo.x() + 100 * tile, tile);
  const double ey = std::fmod(p.y() - o.room_lo.y() + 100 * tile, tile);
  if (ex < 0.012 || ey < 0.012) return {{0.80f, 0.80f, 0.80f}};
  const float speck = fbm(p.x(), p.y(), 0.008f, 2, seed) > 0.72f ? 0.7f : 1.f;
  return {Eigen::Vector3f(0.86f, 0.86f, 0.84f) * speck};
}

std::uint32_t pack_bgra(const Eigen::Vector3f& bgr) {
  auto c = [](float v) { return static_cast<std::uint32_t>(std::clamp(v + 0.5f, 0.f, 255.f)); };
  return c(bgr[0]) | (c(bgr[1]) << 8) | (c(bgr[2]) << 16) | (255u << 24);
}

void build_mips(MipTexture* tex) {
  while (tex->levels.back().width > 8 && tex->levels.back().height > 8) {
    const TextureLevel& src = tex->levels.back();
    TextureLevel dst;
    dst.width = src.width / 2;
    dst.height = src.height / 2;
    dst.texels_per_m_u = src.texels_per_m_u * static_cast<float>(dst.width) / src.width;
    dst.texels_per_m_v = src.texels_per_m_v * static_cast<float>(dst.height) / src.height;
    dst.texels.resize(static_cast<std::size_t>(dst.width) * dst.height);
    for (int y = 0; y < dst.height; ++y)
      for (int x = 0; x < dst.width; ++x) {
        std::uint32_t sum[4] = {0, 0, 0, 0};
        for (int k = 0; k < 4; ++k) {
          const std::uint32_t t = src.texels[(2 * y + k / 2) * src.width + 2 * x + k % 2];
          for (int c = 0; c < 4; ++c) sum[c] += (t >> (8 * c)) & 0xffu;
        }
        dst.texels[y * dst.width + x] =
            ((sum[0] + 2) / 4) | (((sum[1] + 2) / 4) << 8) | (((sum[2] + 2) / 4) << 16) | (((sum[3] + 2) / 4) << 24);
      }
    tex->levels.push_back(std::move(dst));
  }
}

}  // namespace

double Lighting::irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  const double side = std::clamp((gradient_mid_x - p.x()) / gradient_half_width, -1.0, 1.0);
  return (1.0 + gradient * side) * lamps(p, n);
}

double Lighting::lamps(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  double e = ambient;
  for (const auto& l : lights) {
    const Eigen::Vector3d d = l.position - p;
    const double r2 = d.squaredNorm();
    const double r = std::sqrt(r2);
    const double cos_surface = n.dot(d) / r;
    if (cos_surface <= 0.0) continue;
    // A ceiling panel faces down: its emission cosine is d.z / r.
    const double cos_light = l.downward ? std::max(0.0, d.z() / r) : 1.0;
    e += l.power * cos_surface * cos_light / r2;
  }
  return e;
}

double Occluder::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int* face) const {
  double t0 = -1e30, t1 = 1e30;
  int f = -1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return -1.0;
      continue;
    }
    double ta = (lo[a] - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
    int fa = 2 * a, fb = 2 * a + 1;
    if (ta > tb) {
      std::swap(ta, tb);
      std::swap(fa, fb);
    }
    if (ta > t0) {
      t0 = ta;
      f = fa;
    }
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t0 <= 0.0) return -1.0;
  *face = f;
  return t0;
}

Scene::Scene(const SceneOptions& options, const LandmarkMap& map) : options_(options) {
  const Eigen::Vector3d size = options_.room_hi - options_.room_lo;
  if ((size.array() <= 0.5).any())
    throw std::invalid_argument("room must be larger than 0.5 m along every axis");
  if (!is_supported_family(map.family()))
    make_tag_pattern(map.family(), 0);  // throws with the list of supported families
  for (const Landmark& l : map.landmarks()) {
    for (const Eigen::Vector3d& c : l.world_corners())
      if (!contains(c, -1e-3))
        throw std::invalid_argument("marker " + std::to_string(l.id) + " lies outside the room [" +
                                    std::to_string(options_.room_lo.x()) + ".." + std::to_string(options_.room_hi.x()) +
                                    "] x [" + std::to_string(options_.room_lo.y()) + ".." +
                                    std::to_string(options_.room_hi.y()) + "] x [" +
                                    std::to_string(options_.room_lo.z()) + ".." + std::to_string(options_.room_hi.z()) + "]");
    SceneMarker m;
    m.id = l.id;
    m.size = l.size;
    m.world_from_marker = l.world_from_marker;
    m.texture = std::make_shared<MarkerTexture>(make_tag_pattern(map.family(), l.id), l.size, options_.marker_margin,
                                                options_.black_albedo, options_.white_albedo);
    markers_.push_back(std::move(m));
  }
  build_lighting();
  for (SceneMarker& m : markers_) {
    // Irradiance plane over the sheet, from three points (lighting varies slowly across it).
    const Eigen::Vector3d n = m.world_from_marker.linear().col(2);
    const double h = m.texture->sheet_half_width();
    const MarkerTexture& t = *m.texture;
    auto e_at = [&](double u, double v) {
      return lighting_.irradiance(m.world_from_marker * Eigen::Vector3d(u, v, 0.0), n);
    };
    const double e_c = e_at(0, 0), e_u = e_at(h, 0), e_v = e_at(0, h);
    const double per_cell = t.cell_size();
    m.ex = static_cast<float>((e_u - e_c) / h * per_cell);   // per cell along x (right)
    m.ey = static_cast<float>(-(e_v - e_c) / h * per_cell);  // per cell along y (down)
    const double c0 = t.to_cell_x(0.f);
    m.e0 = static_cast<float>(e_c - m.ex * c0 - m.ey * c0);
  }
  bake_faces();
  place_occluders();
}

bool Scene::contains(const Eigen::Vector3d& p, double margin) const {
  return (p.array() >= options_.room_lo.array() + margin).all() && (p.array() <= options_.room_hi.array() - margin).all();
}

void Scene::build_lighting() {
  const Eigen::Vector3d& lo = options_.room_lo;
  const Eigen::Vector3d& hi = options_.room_hi;
  const double z = hi.z() - 0.01;
  lighting_.lights.clear();
  for (double fx : {0.25, 0.75})
    for (double fy : {0.3, 0.75})
      lighting_.lights.push_back({Eigen::Vector3d(lo.x() + fx * (hi.x() - lo.x()), lo.y() + fy * (hi.y() - lo.y()), z), 1.0, true});
  // Reference: the markers' centroid (or the middle of the y = hi wall) facing their normal.
  Eigen::Vector3d ref(0.5 * (lo.x() + hi.x()), hi.y(), 0.5 * (lo.z() + hi.z()));
  Eigen::Vector3d ref_n(0, -1, 0);
  if (!markers_.empty()) {
    ref.setZero();
    ref_n.setZero();
    for (const auto& m : markers_) {
      ref += m.world_from_marker.translation();
      ref_n += m.world_from_marker.linear().col(2);
    }
    ref /= static_cast<double>(markers_.size());
    ref_n.normalize();
  }
  // Ceiling lights scaled so that ambient + lamps give 1 at the reference.
  lighting_.ambient = 0.35;
  Lighting lamps_only = lighting_;
  lamps_only.ambient = 0.0;
  const double lamp = lamps_only.lamps(ref, ref_n);
  for (auto& l : lighting_.lights) l.power *= (1.0 - lighting_.ambient) / std::max(lamp, 1e-9);
  // Daylight from the x = lo side (a window): irradiance scaled by 1 + g at x = lo, 1 - g at
  // x = hi, linearly in between; 1 at the room's middle.
  lighting_.gradient = std::clamp(options_.illumination_gradient, 0.0, 0.95);
  lighting_.gradient_mid_x = 0.5 * (lo.x() + hi.x());
  lighting_.gradient_half_width = 0.5 * (hi.x() - lo.x());
}

void Scene::bake_faces() {
  const Eigen::Vector3d& lo = options_.room_lo;
  const Eigen::Vector3d& hi = options_.room_hi;
  // axis, at hi?, u axis, u sign, v axis, v sign (see scene.hpp: texture as seen from inside)
  struct Def { int axis; bool at_hi; int ua; double us; int va; double vs; };
  const Def defs[6] = {{0, false, 1, +1, 2, -1}, {0, true, 1, -1, 2, -1}, {1, false, 0, -1, 2, -1},
                       {1, true, 0, +1, 2, -1},  {2, false, 0, +1, 1, +1}, {2, true, 0, +1, 1, -1}};
  for (int f = 0; f < 6; ++f) {
    const Def& d = defs[f];
    RoomFace& face = faces_[f];
    face.axis = d.axis;
    face.coord = d.at_hi ? hi[d.axis] : lo[d.axis];
    face.u_axis = d.ua;
    face.v_axis = d.va;
    face.u_sign = d.us;
    face.v_sign = d.vs;
    face.u_origin = d.us > 0 ? lo[d.ua] : hi[d.ua];
    face.v_origin = d.vs > 0 ? lo[d.va] : hi[d.va];
    face.normal = Eigen::Vector3d::Zero();
    face.normal[d.axis] = d.at_hi ? -1.0 : 1.0;

    const double texel = f == 3 ? options_.wall_texel_m : options_.texel_m;
    TextureLevel level;
    level.texels_per_m_u = level.texels_per_m_v = static_cast<float>(1.0 / texel);
    level.width = static_cast<int>(std::ceil((hi[d.ua] - lo[d.ua]) / texel));
    level.height = static_cast<int>(std::ceil((hi[d.va] - lo[d.va]) / texel));
    level.texels.resize(static_cast<std::size_t>(level.width) * level.height);
    // Irradiance varies slowly: evaluate it on a coarse grid and interpolate.
    const double step = 0.04;
    const int gw = static_cast<int>(std::ceil(level.width * texel / step)) + 2;
    const int gh = static_cast<int>(std::ceil(level.height * texel / step)) + 2;
    std::vector<float> e_grid(static_cast<std::size_t>(gw) * gh);
    for (int gj = 0; gj < gh; ++gj)
      for (int gi = 0; gi < gw; ++gi) {
        Eigen::Vector3d p;
        p[d.axis] = face.coord;
        p[d.ua] = face.u_origin + d.us * gi * step;
        p[d.va] = face.v_origin + d.vs * gj * step;
        e_grid[gj * gw + gi] = static_cast<float>(lighting_.irradiance(p, face.normal));
      }
    for (int j = 0; j < level.height; ++j)
      for (int i = 0; i < level.width; ++i) {
        Eigen::Vector3d p;
        p[d.axis] = face.coord;
        p[d.ua] = face.u_origin + d.us * (i + 0.5) * texel;
        p[d.va] = face.v_origin + d.vs * (j + 0.5) * texel;
        const Albedo a = f < 4 ? wall_albedo(f, p, options_, lighting_.lights)
                               : (f == 4 ? floor_albedo(p, options_) : ceiling_albedo(p, options_, lighting_.lights));
        Eigen::Vector3f bgr(a.rgb[2], a.rgb[1], a.rgb[0]);
        if (a.emissive) {
          bgr = Eigen::Vector3f(250.f, 254.f, 255.f);
        } else {
          const double gx = (i + 0.5) * texel / step, gy = (j + 0.5) * texel / step;
          const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
          const float fx = static_cast<float>(gx - ix), fy = static_cast<float>(gy - iy);
          const float* g0 = &e_grid[iy * gw + ix];
          const float* g1 = g0 + gw;
          const float e = (g0[0] * (1 - fx) + g0[1] * fx) * (1 - fy) + (g1[0] * (1 - fx) + g1[1] * fx) * fy;
          bgr = (bgr.array() * lighting_.tint_bgr.array()).matrix() * (255.f * e);
        }
        level.texels[j * level.width + i] = pack_bgra(bgr);
      }
    face.texture.levels.clear();
    face.texture.levels.push_back(std::move(level));
    build_mips(&face.texture);
  }
}

void Scene::place_occluders() {
  occluders_.clear();
  if (options_.occluders <= 0 || markers_.empty()) return;
  SplitMix64 rng(options_.occluder_seed * 0x2545f4914f6cdd1dULL + 0x0cc1);
  for (int k = 0; k < options_.occluders; ++k) {
    const SceneMarker& m = markers_[rng.next() % markers_.size()];
    const Eigen::Vector3d n = m.world_from_marker.linear().col(2);
    const Eigen::Vector3d side = m.world_from_marker.linear().col(0);
    Eigen::Vector3d c = m.world_from_marker.translation() + n * rng.uniform(0.35, 1.3) + side * rng.uniform(-0.35, 0.35);
    const double w = rng.uniform(0.03, 0.07);
    Occluder o;
    o.lo = Eigen::Vector3d(c.x() - w / 2, c.y() - w / 2, options_.room_lo.z());
    o.hi = Eigen::Vector3d(c.x() + w / 2, c.y() + w / 2, options_.room_lo.z() + rng.uniform(1.2, 2.1));
    if (!contains(0.5 * (o.lo + o.hi), 0.0)) continue;
    const float albedo = static_cast<float>(rng.uniform(0.12, 0.4));
    const Eigen::Vector3d mid = 0.5 * (o.lo + o.hi);
    for (int f = 0; f < 6; ++f) {
      Eigen::Vector3d nf = Eigen::Vector3d::Zero();
      nf[f / 2] = f % 2 ? 1.0 : -1.0;
      const float e = static_cast<float>(lighting_.irradiance(mid + nf * w / 2, nf));
      o.face_bgr[f] = lighting_.tint_bgr * (255.f * albedo * e);
    }
    occluders_.push_back(o);
  }
}

}  // namespace yolotag::sim
