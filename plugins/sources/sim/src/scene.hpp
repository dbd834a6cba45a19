#pragma once
// The simulated lab: a box room with textured walls, floor and ceiling (procedural, baked with
// the room's lighting into mip-mapped textures once), the markers of a LandmarkMap printed on
// sheets with a white margin, and optional occluders (vertical poles between the flight area
// and the marker wall).
//
// World frame as the map's: z up. The room is the box [lo, hi]; by default x in [0, 6.10],
// y in [0.15, 6.00], z in [0, 2.44]: 6.10 m x 5.85 m x 2.44 m with the marker wall at y = 6.0.

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "marker_texture.hpp"

namespace yolotag {
class LandmarkMap;
}

namespace yolotag::sim {

// One level of a mip-mapped texture: BGRA8 texels, row-major.
struct TextureLevel {
  int width = 0, height = 0;
  float texels_per_m_u = 0.f, texels_per_m_v = 0.f;
  std::vector<std::uint32_t> texels;
};
struct MipTexture {
  std::vector<TextureLevel> levels;  // level 0 is the finest
};

// One face of the room box, seen from inside.
struct RoomFace {
  int axis = 0;        // 0 x, 1 y, 2 z: the plane is world[axis] == coord
  double coord = 0.0;
  int u_axis = 0, v_axis = 1;  // world axes along the texture's columns and rows
  double u_origin = 0.0, v_origin = 0.0;  // world coordinates of texel (0, 0)'s corner
  double u_sign = 1.0, v_sign = 1.0;       // +1: texture coordinate grows with the world axis
  Eigen::Vector3d normal;                   // pointing into the room
  MipTexture texture;
};

struct PointLight {
  Eigen::Vector3d position;
  double power = 1.0;
  bool downward = true;  // a ceiling panel: emits into the lower half space with a cosine lobe
};

// Irradiance model shared by the baked room and the markers (so both are lit alike).
struct Lighting {
  double ambient = 0.35;
  std::vector<PointLight> lights;
  Eigen::Vector3f tint_bgr{0.94f, 0.98f, 1.0f};  // slightly warm lamps
  // Side light: irradiance x (1 + gradient * s), s = +1 at x = mid - half_width .. -1 at mid + half.
  double gradient = 0.0, gradient_mid_x = 0.0, gradient_half_width = 1.0;
  double irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const;
  double lamps(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const;  // without the side light
};

struct SceneMarker {
  int id = -1;
  double size = 0.0;
  Eigen::Isometry3d world_from_marker = Eigen::Isometry3d::Identity();
  std::shared_ptr<const MarkerTexture> texture;
  // Irradiance on the sheet, as a plane in cell space: E(x, y) = e0 + ex x + ey y.
  float e0 = 1.f, ex = 0.f, ey = 0.f;
};

// A solid box (lab pole, stand) that can hide parts of markers.
struct Occluder {
  Eigen::Vector3d lo, hi;
  std::array<Eigen::Vector3f, 6> face_bgr;  // shaded colour (0..255) of faces -x, +x, -y, +y, -z, +z
  // Ray-box intersection: entry distance along `dir` from `origin`, or a negative value.
  double intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, int* face) const;
};

struct SceneOptions {
  Eigen::Vector3d room_lo{0.0, 0.15, 0.0};
  Eigen::Vector3d room_hi{6.10, 6.00, 2.44};
  double marker_margin = 0.05;      // white paper beyond the black square, metres
  float black_albedo = 0.06f, white_albedo = 0.85f;
  double illumination_gradient = 0.0;  // side light: +g at x = lo .. -g at x = hi (0 = none)
  int occluders = 0;                 // number of poles
  std::uint64_t occluder_seed = 0;
  std::uint32_t texture_seed = 0;    // varies the room's textures
  double wall_texel_m = 0.005;       // texture resolution of the marker wall
  double texel_m = 0.01;             // of the other faces
};

class Scene {
 public:
  // Throws std::invalid_argument for a bad room, a marker outside it, or an unsupported family.
  Scene(const SceneOptions& options, const LandmarkMap& map);

  const SceneOptions& options() const { return options_; }
  const std::array<RoomFace, 6>& faces() const { return faces_; }
  const std::vector<SceneMarker>& markers() const { return markers_; }
  const std::vector<Occluder>& occluders() const { return occluders_; }
  const Lighting& lighting() const { return lighting_; }
  bool contains(const Eigen::Vector3d& p, double margin) const;

 private:
  void build_lighting();
  void bake_faces();
  void place_occluders();
  SceneOptions options_;
  Lighting lighting_;
  std::array<RoomFace, 6> faces_;
  std::vector<SceneMarker> markers_;
  std::vector<Occluder> occluders_;
};

}  // namespace yolotag::sim
