#pragma once
// Renders the sharp (infinitely short exposure) image of the scene seen by the rendering lens
// from a camera pose, and the distance along each pixel's ray (for motion blur).
//
// How: per-pixel ray casting with rays undistorted once (RayTable). The room is a box, so
// each ray leaves it through exactly one face: three plane distances, the nearest wins, one
// bilinear fetch from that face's mip level chosen by the pixel's footprint. The room can be
// cast at half resolution each way and upsampled bilinearly (room_subsampling 2): its
// textures are smooth, and the fetches are most of the render time. Markers are
// drawn over their image bounding box with exact area sampling of the pixel footprint in
// cell space (MarkerTexture::box_mean), blended by coverage with what lies behind them.
// Occluders are drawn last, depth tested.

#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "lens.hpp"
#include "scene.hpp"

namespace yolotag::sim {

class Renderer {
 public:
  // optics_blur_px: sigma of the lens' point-spread function. It is applied where the scene
  // has sharp detail — the printed sheets — by widening their area-sampling box to the same
  // variance (box width sqrt(1 + 12 sigma^2) pixels); the room's textures are band-limited.
  // room_subsampling: 1 casts the room at every pixel, 2 on a half-resolution raster.
  Renderer(const CameraModel& lens, std::shared_ptr<const Scene> scene, double optics_blur_px = 0.0,
           int room_subsampling = 1);

  // world_from_camera: the optical frame (x right, y down, z forward) in the world.
  // bgr: CV_8UC3, (re)allocated to the lens size; depth: metres along each pixel's ray to the
  // markers and occluders drawn there, +inf where only the room is seen (see distance()).
  void render(const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr, std::vector<float>* depth) const;
  // Distance along the ray of pixel (col, row) to what it sees, from render()'s depth buffer.
  float distance(const Eigen::Isometry3d& world_from_camera, int col, int row, const std::vector<float>& depth) const;

  const CameraModel& lens() const { return lens_; }
  const RayTable& rays() const { return rays_; }
  const Scene& scene() const { return *scene_; }

 private:
  // The raster the room is cast on: its size, the rays through its pixels and block corners,
  // and its pixel size in image pixels.
  struct RoomRaster {
    int width = 0, height = 0, blocks_x = 0, blocks_y = 0;
    float pixel_size = 1.f;
    std::vector<float> grid_rays;   // xyz of the rays through the block corners
    std::vector<float> x, y, z;     // per-pixel rays (empty: the RayTable's)
  };
  void render_room(const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr) const;
  void render_marker(const SceneMarker& marker, const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr,
                     float* depth) const;
  void render_occluder(const Occluder& occluder, const Eigen::Isometry3d& world_from_camera, cv::Mat* bgr,
                       float* depth) const;
  // Image rectangle [x0, x1) x [y0, y1) that may show the given world points' hull; the whole
  // image when a point is behind or too close to the camera. False when surely off-image.
  bool image_bounds(const std::vector<Eigen::Vector3d>& world_points, const Eigen::Isometry3d& world_from_camera,
                    int* x0, int* y0, int* x1, int* y1) const;

  static constexpr int kBlock = 8;  // room pixels are interpolated inside kBlock^2 blocks
  CameraModel lens_;
  RayTable rays_;
  std::shared_ptr<const Scene> scene_;
  float footprint_scale_ = 1.f;
  RoomRaster room_;
};

}  // namespace yolotag::sim
