// The whole classic path on rendered images: the lab wall drawn by the supersampling renderer
// through the Bebop2 camera (with its distortion), markers found by the `apriltag` plugin,
// the pose solved by `epnp` and `ippe`. The error budget is libapriltag's corner noise.

#include <gtest/gtest.h>

#include <iostream>

#include "yolotag/pnp/test_scene.hpp"
#include "yolotag/apriltag/tag_renderer.hpp"

using yolotag::Frame;
using yolotag::PluginKind;
using yolotag::PoseEstimate;
using yolotag::testkit::PluginHarness;

TEST(RenderedMarkers, EpnpAndIppeRecoverTheBodyPose) {
  const yolotag::apriltag::TagRenderer renderer(*scene::camera());
  PluginHarness detector("plugin: apriltag\ndecimate: 2", PluginKind::kDetector);
  const std::vector<Eigen::Isometry3d> poses = {
      scene::body(2.8, 3.0, 1.0, 90),           scene::body(1.6, 3.3, 0.9, 70, 2, -3),
      scene::body(4.0, 3.6, 1.1, 108, -3, 2),   scene::body(2.3, 4.4, 0.95, 80),
      scene::body(3.2, 2.2, 1.2, 96, 1, 4),     scene::body(2.6, 4.8, 0.8, 112, 0, -2)};
  for (const char* solver : {"epnp", "ippe"}) {
    PluginHarness h(std::string("plugin: ") + solver, PluginKind::kSolver, scene::options());
    double sum2 = 0.0, yaw2 = 0.0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      Frame f;
      f.t = static_cast<double>(i) * 10.0;
      f.image = renderer.render(*scene::wall(), "tag36h11", poses[i] * scene::mount());
      const auto dets = detector.detect(f);
      ASSERT_GE(dets.size(), 2u) << i;
      const PoseEstimate p = h.solve(f, dets);
      ASSERT_TRUE(p.valid) << i << ": " << p.reason;
      EXPECT_EQ(p.marker_ids.size(), dets.size()) << i;
      EXPECT_LT(p.reprojection_error_px, 0.5) << i;
      const double e = scene::position_error(p, poses[i]);
      const double yaw = yolotag::wrap_angle(p.xyz_yaw().yaw - yolotag::to_xyz_yaw(poses[i]).yaw);
      EXPECT_LT(e, 0.04) << solver << " pose " << i << " with " << dets.size() << " markers";
      EXPECT_LT(std::abs(yaw) * 180 / M_PI, 1.0) << solver << " pose " << i;
      sum2 += e * e;
      yaw2 += yaw * yaw;
    }
    const double rms = std::sqrt(sum2 / poses.size());
    std::cout << solver << ": position RMS " << rms * 100 << " cm, yaw RMS "
              << std::sqrt(yaw2 / poses.size()) * 180 / M_PI << " deg over " << poses.size() << " rendered frames\n";
    EXPECT_LT(rms, 0.02);
  }
}
