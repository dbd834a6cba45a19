// The conventions the whole framework agrees on: REP-103 frames, yaw, the camera mount, the
// corner order and the pixel convention.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include "yolotag/camera_model.hpp"
#include "yolotag/detection.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/pipeline_config.hpp"

using namespace yolotag;

TEST(Conventions, YawIsTheHeadingOfBodyXAndSurvivesRollPitch) {
  const Eigen::Matrix3d r = rotation_from_rpy(0.1, -0.2, 1.2);
  EXPECT_NEAR(yaw_of(r), 1.2, 1e-12);
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = r;
  p.translation() = Eigen::Vector3d(1, 2, 3);
  const Eigen::Isometry3d q = with_xyz_yaw(p, {4, 5, 6, -2.0});
  EXPECT_NEAR(to_xyz_yaw(q).yaw, -2.0, 1e-12);
  EXPECT_NEAR(q.translation().z(), 6.0, 1e-12);
  // Roll and pitch are kept: the body z axis has the same tilt from the vertical.
  EXPECT_NEAR(q.rotation().col(2).z(), p.rotation().col(2).z(), 1e-12);
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);  // (-pi, pi]
}

TEST(Conventions, DefaultMountLooksAlongBodyX) {
  const Eigen::Isometry3d body_from_camera = CameraMount{}.body_from_camera();
  // Optical z (forward) is body x; optical x (right) is body -y; optical y (down) is body -z.
  EXPECT_TRUE(body_from_camera.rotation().col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(body_from_camera.rotation().col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(body_from_camera.rotation().col(1).isApprox(-Eigen::Vector3d::UnitZ()));
  // A 10-degree downward tilt is a positive pitch of the camera_link.
  CameraMount tilted;
  tilted.rpy_deg = Eigen::Vector3d(0, 10, 0);
  EXPECT_LT(tilted.body_from_camera().rotation().col(2).z(), -0.17);
}

TEST(Conventions, MarkerCornersAppearInOrderInTheImageAndPixelCentresAreIntegers) {
  const CameraModel cam = CameraModel::load_yaml(test::config_dir() + "/bebop2_camera.yaml");
  const LandmarkMap map = LandmarkMap::load_yaml(test::config_dir() + "/lab_wall_map.yaml");
  // The drone 2 m in front of marker 4, at its height, facing the wall (yaw +90 degrees).
  const Landmark& m = *map.find(4);
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.linear() = rotation_from_rpy(0, 0, M_PI / 2);
  world_from_body.translation() = m.world_from_marker.translation() - Eigen::Vector3d(0, 2.0, 0);
  const Eigen::Isometry3d camera_from_world = (world_from_body * CameraMount{}.body_from_camera()).inverse();
  std::array<cv::Point2d, 4> px;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(cam.project(camera_from_world * m.world_corners()[i], &px[i]));
  EXPECT_LT(px[kTopLeft].x, px[kTopRight].x);
  EXPECT_LT(px[kTopLeft].y, px[kBottomLeft].y);
  EXPECT_GT(px[kBottomRight].x, px[kBottomLeft].x);
  EXPECT_GT(px[kBottomRight].y, px[kTopRight].y);
  // The marker centre is on the optical axis: it lands on the principal point, a pixel
  // coordinate in OpenCV's convention (centre of pixel (0,0) at (0,0)).
  cv::Point2d centre;
  ASSERT_TRUE(cam.project(camera_from_world * m.world_from_marker.translation(), &centre));
  EXPECT_NEAR(centre.x, cam.cx(), 1e-9);
  EXPECT_NEAR(centre.y, cam.cy(), 1e-9);
}
