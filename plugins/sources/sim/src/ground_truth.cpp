#include "ground_truth.hpp"

#include <algorithm>

namespace yolotag::sim {

std::vector<Detection> visible_markers(const Scene& scene, const CameraModel& lens,
                                       const Eigen::Isometry3d& world_from_camera) {
  std::vector<Detection> out;
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();
  const Eigen::Vector3d eye = world_from_camera.translation();
  const double xmax = lens.width() - 0.5, ymax = lens.height() - 0.5;
  for (const SceneMarker& m : scene.markers()) {
    // Facing the camera?
    if ((m.world_from_marker.inverse() * eye).z() <= 0.0) continue;
    const double s = 0.5 * m.size;
    const Eigen::Vector3d local[4] = {{-s, s, 0}, {s, s, 0}, {s, -s, 0}, {-s, -s, 0}};  // TL TR BR BL
    Detection d;
    d.id = m.id;
    d.detector = "sim";
    bool in_front = true;
    for (int k = 0; k < 4; ++k) {
      cv::Point2d px;
      if (!lens.project(camera_from_world * (m.world_from_marker * local[k]), &px)) {
        in_front = false;
        break;
      }
      d.corners[k] = px;
    }
    if (!in_front) continue;
    // Visible fraction on an 8x8 grid of points over the black square.
    int visible = 0;
    constexpr int kGrid = 8;
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; j < kGrid; ++j) {
        const Eigen::Vector3d pm(-s + (2 * s) * (i + 0.5) / kGrid, -s + (2 * s) * (j + 0.5) / kGrid, 0.0);
        const Eigen::Vector3d pw = m.world_from_marker * pm;
        cv::Point2d px;
        if (!lens.project(camera_from_world * pw, &px)) continue;
        if (px.x < -0.5 || px.y < -0.5 || px.x > xmax || px.y > ymax) continue;
        const Eigen::Vector3d ray = pw - eye;
        const double dist = ray.norm();
        bool hidden = false;
        for (const Occluder& o : scene.occluders()) {
          int face;
          const double t = o.intersect(eye, ray / dist, &face);
          if (t > 0.0 && t < dist) {
            hidden = true;
            break;
          }
        }
        visible += hidden ? 0 : 1;
      }
    if (visible == 0) continue;
    d.confidence = static_cast<double>(visible) / (kGrid * kGrid);
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (const auto& c : d.corners) {
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x);
      y0 = std::min(y0, c.y), y1 = std::max(y1, c.y);
    }
    x0 = std::max(x0, -0.5), y0 = std::max(y0, -0.5), x1 = std::min(x1, xmax), y1 = std::min(y1, ymax);
    d.box = cv::Rect2d(x0, y0, std::max(0.0, x1 - x0), std::max(0.0, y1 - y0));
    out.push_back(d);
  }
  return out;
}

}  // namespace yolotag::sim
