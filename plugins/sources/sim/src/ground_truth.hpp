#pragma once
// Ground-truth marker corners of one image: every marker at least partly visible, its four
// corners projected through the rendering lens (with distortion) in the framework's order
// (TL, TR, BR, BL) and pixel convention. `confidence` carries the visible fraction of the
// black square (inside the image and not hidden by an occluder), so consumers can choose.

#include <vector>

#include <Eigen/Geometry>

#include "scene.hpp"
#include "yolotag/camera_model.hpp"
#include "yolotag/detection.hpp"

namespace yolotag::sim {

std::vector<Detection> visible_markers(const Scene& scene, const CameraModel& lens,
                                       const Eigen::Isometry3d& world_from_camera);

}  // namespace yolotag::sim
