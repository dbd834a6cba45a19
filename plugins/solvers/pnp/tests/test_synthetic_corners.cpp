// The `epnp` and `ippe` solvers, loaded as plugins, on projected marker corners with known
// noise: exact recovery, accuracy with 1 to 8 markers, one outlier marker, unknown ids, gating,
// the planar ambiguity, the camera extrinsic and an honest covariance.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "yolotag/pnp/correspondences.hpp"
#include "yolotag/pnp/covariance.hpp"
#include "yolotag/pnp/pose_candidates.hpp"
#include "yolotag/pnp/test_scene.hpp"
#include "yolotag/errors.hpp"

using yolotag::Detection;
using yolotag::Frame;
using yolotag::PluginKind;
using yolotag::PoseEstimate;
using yolotag::testkit::PluginHarness;

namespace {

PoseEstimate solve(PluginHarness& h, const std::vector<Detection>& d, double t = 0.0) {
  Frame f;
  f.t = t;
  return h.solve(f, d);
}

// Poses around the room, 1.3-4 m from the wall, facing it within +-25 deg.
std::vector<Eigen::Isometry3d> room_poses() {
  return {scene::body(2.8, 3.0, 1.0, 90), scene::body(1.5, 2.5, 0.9, 75, 2, -3),
          scene::body(4.0, 3.5, 1.1, 105, -3, 2), scene::body(2.2, 4.4, 0.95, 80), scene::body(3.3, 2.0, 1.2, 95, 1, 4),
          scene::body(2.6, 4.7, 0.8, 110, 0, -2)};
}

class Solvers : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Solvers, RecoversExactPoseFromExactCorners) {
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  std::mt19937 rng(1);
  for (const auto& truth : room_poses()) {
    const auto dets = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.0, rng);
    ASSERT_GE(dets.size(), 3u);
    const PoseEstimate p = solve(h, dets);
    ASSERT_TRUE(p.valid) << p.reason;
    EXPECT_LT(scene::position_error(p, truth), 1e-6);
    EXPECT_LT(scene::rotation_error_deg(p, truth), 1e-5);
    EXPECT_LT(p.reprojection_error_px, 1e-4);
    EXPECT_EQ(p.marker_ids.size(), dets.size());
    // The 4-D view is the same pose.
    EXPECT_NEAR(p.xyz_yaw().yaw, yolotag::to_xyz_yaw(truth).yaw, 1e-7);
  }
}

TEST_P(Solvers, AccuracyWithOneToEightMarkersUnderCornerNoise) {
  // 0.3 px corner noise (libapriltag's own level on sharp images), from 3 m in front of the
  // wall centre where all eight markers are in view; the k nearest the image centre are used.
  // The answer must be the maximum-likelihood pose (LM started at the truth reaches the same
  // minimum) and the error must shrink with more markers. Frontal views of one plane couple
  // lateral position with yaw, so even eight markers leave ~2 cm at 3 m: that is the
  // information in the corners (the covariance test checks the solver knows it).
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  std::mt19937 rng(7);
  const Eigen::Isometry3d truth = scene::body(2.84, 3.0, 0.9, 90);
  std::vector<double> rms_by_k;
  for (int k : {1, 2, 4, 8}) {
    double sum2 = 0.0;
    int at_optimum = 0;
    const int trials = 40;
    for (int trial = 0; trial < trials; ++trial) {
      auto dets = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.3, rng);
      ASSERT_EQ(dets.size(), 8u);
      std::sort(dets.begin(), dets.end(), [](const Detection& a, const Detection& b) {
        return std::abs(a.corners[0].x - 428) < std::abs(b.corners[0].x - 428);
      });
      dets.resize(static_cast<std::size_t>(k));
      const PoseEstimate p = solve(h, dets, trial * 10.0);  // far apart: no previous-pose help
      ASSERT_TRUE(p.valid) << k << ": " << p.reason;
      sum2 += std::pow(scene::position_error(p, truth), 2);
      // The optimum next to the truth.
      const auto corr = yolotag::pnp::build_correspondences(dets, *scene::wall(), *scene::camera());
      std::vector<int> all(corr.markers.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
      const auto pts = yolotag::pnp::points_of(corr, all);
      const auto best = yolotag::pnp::refine_lm(
          yolotag::pnp::CameraPose::from((truth * scene::mount()).inverse()), pts, *scene::camera());
      if ((yolotag::pnp::body_pose(best, scene::mount()).translation() - p.world_from_body.translation()).norm() <
          1e-4) {
        ++at_optimum;
      }
    }
    const double rms = std::sqrt(sum2 / trials);
    rms_by_k.push_back(rms);
    std::cout << GetParam() << " " << k << " markers: position RMS " << rms * 100 << " cm, at the optimum "
              << at_optimum << " of " << trials << "\n";
    // One marker: the planar twins make some solves land on the other minimum.
    EXPECT_GE(at_optimum, k == 1 ? trials / 2 : trials - 1) << k;
  }
  EXPECT_LT(rms_by_k[3], 0.03);
  EXPECT_LT(rms_by_k[3], rms_by_k[2]);
  EXPECT_LT(rms_by_k[2], rms_by_k[1]);
  EXPECT_LT(rms_by_k[1], rms_by_k[0]);
}

TEST_P(Solvers, OneOutlierMarkerIsRejected) {
  // A wrong id: the detection of one marker claims the id of another one (0.58 m off). The
  // robust solve must give the pose of the other markers alone, whatever the noise draw (that
  // pose is up to 19 cm from the truth for some draws of these oblique views with 2-4 markers:
  // the accuracy is AccuracyWithOneToEightMarkersUnderCornerNoise's business).
  std::mt19937 rng(3);
  PluginHarness robust(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  PluginHarness clean(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  PluginHarness naive(std::string("plugin: ") + GetParam() + "\nreject_outliers: false\nmax_reproj_px: 1000",
                      PluginKind::kSolver, scene::options());
  int solves = 0, same_markers = 0;
  double t = 0.0;
  for (int draw = 0; draw < 10; ++draw) {
    for (const auto& truth : room_poses()) {
      t += 10.0;  // far apart: no previous-pose help
      auto dets = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.3, rng);
      ASSERT_GE(dets.size(), 3u);
      std::vector<Detection> others = dets;
      others.erase(others.begin() + 1);
      const PoseEstimate reference = solve(clean, others, t);
      ASSERT_TRUE(reference.valid) << reference.reason;
      dets[1].id = dets[1].id == 8 ? 1 : dets[1].id + 1;
      const PoseEstimate p = solve(robust, dets, t);
      ASSERT_TRUE(p.valid) << p.reason;
      // Never more than the other markers; where few are in view, a 2-marker consensus may
      // also drop a correct one whose corners it extrapolates badly (then the pose is that of
      // fewer markers, still far better than the naive one).
      EXPECT_TRUE(std::includes(reference.marker_ids.begin(), reference.marker_ids.end(), p.marker_ids.begin(),
                                p.marker_ids.end()))
          << "draw " << draw;
      if (p.marker_ids == reference.marker_ids) {
        ++same_markers;
        EXPECT_LT((p.world_from_body.translation() - reference.world_from_body.translation()).norm(), 1e-6)
            << "draw " << draw;
      }
      EXPECT_LT(p.reprojection_error_px, 1.0);
      // Without the consensus the same input lands far from the other markers' pose: the test
      // has teeth.
      const PoseEstimate q = solve(naive, dets, t);
      EXPECT_GT((q.world_from_body.translation() - reference.world_from_body.translation()).norm(), 0.05)
          << "draw " << draw;
      ++solves;
    }
  }
  EXPECT_EQ(solves, 60);
  std::cout << GetParam() << ": the robust solve kept exactly the other markers in " << same_markers << " of "
            << solves << "\n";
  EXPECT_GE(same_markers, solves * 19 / 20);  // a correct marker dropped too in at most 1 of 20
}

TEST_P(Solvers, SingleMarkerGivesAPose) {
  // One marker at 0.2 px noise, 1.3-4 m away: the planar twin makes a few solves land on the
  // other minimum (far poses most), so the bound is on the median of 21 draws per pose.
  std::mt19937 rng(17);
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  for (const auto& truth : room_poses()) {
    std::vector<double> position, rotation;
    for (int draw = 0; draw < 21; ++draw) {
      auto dets = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.2, rng);
      ASSERT_FALSE(dets.empty());
      dets.resize(1);
      const PoseEstimate p = solve(h, dets, draw * 10.0);
      ASSERT_TRUE(p.valid) << p.reason;
      EXPECT_EQ(p.marker_ids.size(), 1u);
      position.push_back(scene::position_error(p, truth));
      rotation.push_back(scene::rotation_error_deg(p, truth));
    }
    std::sort(position.begin(), position.end());
    std::sort(rotation.begin(), rotation.end());
    std::cout << GetParam() << " single marker at " << truth.translation().transpose() << ": position median "
              << position[10] * 100 << " cm, max " << position.back() * 100 << " cm; rotation median "
              << rotation[10] << " deg, max " << rotation.back() << " deg\n";
    EXPECT_LT(position[10], 0.15);
    EXPECT_LT(rotation[10], 5.0);
  }
}

TEST_P(Solvers, BodyPoseGoesThroughTheCameraExtrinsic) {
  // A camera pitched down 15 deg, 12 cm ahead and 4 cm below the body centre.
  yolotag::CameraMount m;
  m.xyz = Eigen::Vector3d(0.12, 0.01, -0.04);
  m.rpy_deg = Eigen::Vector3d(0, 15, 0);
  const Eigen::Isometry3d mount = m.body_from_camera();
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options(mount));
  std::mt19937 rng(19);
  const Eigen::Isometry3d truth = scene::body(2.4, 3.5, 1.4, 95);
  const auto dets = scene::project(*scene::wall(), *scene::camera(), truth, mount, 0.0, rng);
  const PoseEstimate p = solve(h, dets);
  ASSERT_TRUE(p.valid) << p.reason;
  EXPECT_LT(scene::position_error(p, truth), 1e-6);
  EXPECT_LT(scene::rotation_error_deg(p, truth), 1e-5);
}

TEST_P(Solvers, CovarianceMatchesTheActualErrors) {
  // Normalised estimation error squared over many noisy solves: for an honest covariance its
  // mean is the dimension (6). The floor pixel_sigma is set to the true noise.
  PluginHarness h(std::string("plugin: ") + GetParam() + "\npixel_sigma: 0.3", PluginKind::kSolver, scene::options());
  std::mt19937 rng(23);
  const Eigen::Isometry3d truth = scene::body(2.5, 3.0, 1.0, 88, 1, -2);
  const Eigen::Vector3d rpy_true(1 * M_PI / 180, -2 * M_PI / 180, 88 * M_PI / 180);
  double nees = 0.0;
  const int trials = 200;
  for (int i = 0; i < trials; ++i) {
    auto dets = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.3, rng);
    dets.resize(std::min<std::size_t>(dets.size(), 3));
    const PoseEstimate p = solve(h, dets, i * 10.0);
    ASSERT_TRUE(p.valid && p.covariance.has_value()) << p.reason;
    const auto& c = *p.covariance;
    ASSERT_LT((c - c.transpose()).norm(), 1e-9 * c.norm());
    Eigen::Matrix<double, 6, 1> e;
    const Eigen::Matrix3d r = p.world_from_body.linear();
    const Eigen::Vector3d rpy(std::atan2(r(2, 1), r(2, 2)), std::asin(-r(2, 0)), std::atan2(r(1, 0), r(0, 0)));
    e.head<3>() = p.world_from_body.translation() - truth.translation();
    for (int k = 0; k < 3; ++k) e(3 + k) = yolotag::wrap_angle(rpy(k) - rpy_true(k));
    nees += e.dot(c.ldlt().solve(e));
  }
  nees /= trials;
  std::cout << GetParam() << " mean NEES " << nees << " (ideal 6)\n";
  EXPECT_GT(nees, 3.0);
  EXPECT_LT(nees, 10.0);
}

INSTANTIATE_TEST_SUITE_P(EpnpAndIppe, Solvers, ::testing::Values("epnp", "ippe"));

namespace {

// A lone marker (id 3) seen from 1.6-2.2 m with 0.5 px corner noise: the two planar
// solutions (each refined) often have about the same reprojection error. Counts the solves
// that returned the twin farther from the truth; `ambiguous` counts the frames where the
// twins' errors were within the ambiguity ratio (2).
struct TwinCount {
  int wrong = 0, ambiguous = 0, distinct = 0;
};
TwinCount wrong_twins(const std::string& yaml, bool with_history) {
  PluginHarness h(yaml, PluginKind::kSolver, scene::options());
  std::mt19937 rng(29);
  TwinCount n;
  for (int i = 0; i < 60; ++i) {
    const double t0 = i * 10.0;
    const Eigen::Isometry3d truth =
        scene::body(2.045 + 0.3 * std::sin(i), 4.1 + 0.3 * std::cos(2 * i), 0.8, 90 + 15 * std::cos(i), 0, 3);
    if (with_history) {
      // The frame before: all markers in view, no ambiguity.
      const auto all = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.3, rng);
      EXPECT_TRUE(solve(h, all, t0).valid);
    }
    auto one = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.5, rng);
    one.erase(std::remove_if(one.begin(), one.end(), [](const Detection& d) { return d.id != 3; }), one.end());
    EXPECT_EQ(one.size(), 1u);
    const PoseEstimate p = solve(h, one, t0 + 1.0 / 30);
    EXPECT_TRUE(p.valid) << p.reason;

    // The twins, as the solver sees them.
    const auto corr = yolotag::pnp::build_correspondences(one, *scene::wall(), *scene::camera());
    const auto pts = yolotag::pnp::points_of(corr, {0});
    std::vector<std::pair<double, Eigen::Isometry3d>> twins;
    for (const auto& s : yolotag::pnp::solve_method(yolotag::pnp::Method::kIppe, pts)) {
      const auto r = yolotag::pnp::refine_lm(s, pts, *scene::camera());
      twins.emplace_back(yolotag::pnp::rms_error(r, pts.world, pts.pixels, *scene::camera()),
                         yolotag::pnp::body_pose(r, scene::mount()));
    }
    EXPECT_EQ(twins.size(), 2u);
    if (twins.size() != 2) continue;
    auto off = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
      return yolotag::pnp::rotation_distance(a.linear(), b.linear()) + (a.translation() - b.translation()).norm();
    };
    // Twins that refinement took to the same minimum pose no question.
    if (off(twins[0].second, twins[1].second) < 0.02) continue;
    ++n.distinct;
    const auto& near = off(twins[0].second, truth) < off(twins[1].second, truth) ? twins[0] : twins[1];
    const auto& far = &near == &twins[0] ? twins[1] : twins[0];
    if (std::max(twins[0].first, twins[1].first) < 2.0 * std::max(0.3, std::min(twins[0].first, twins[1].first))) {
      ++n.ambiguous;
    }
    if (off(p.world_from_body, far.second) < off(p.world_from_body, near.second)) ++n.wrong;
  }
  return n;
}

}  // namespace

TEST_P(Solvers, PlanarAmbiguityResolvedByErrorThenThePreviousPose) {
  const std::string yaml = std::string("plugin: ") + GetParam() + "\n";
  const TwinCount error_only = wrong_twins(yaml, false);
  const TwinCount previous = wrong_twins(yaml, true);
  std::cout << GetParam() << ": " << error_only.distinct << " of 60 frames with two minima, " << error_only.ambiguous
            << " ambiguous; wrong twin by error alone "
            << error_only.wrong << ", with the previous pose " << previous.wrong << "\n";
  EXPECT_GE(error_only.ambiguous, 10) << "the scene must be ambiguous for this test to mean anything";
  EXPECT_GE(error_only.wrong, 5);
  // The previous pose settles them (a rare frame may have both twins equally far from it).
  EXPECT_LE(previous.wrong, 1);
}

TEST(IppeSolver, NonCoplanarMarkersFallBackToEpnp) {
  // A second wall: markers on two planes.
  std::vector<yolotag::Landmark> lms = scene::wall()->landmarks();
  yolotag::Landmark side;
  side.id = 20;
  side.size = 0.2;
  side.world_from_marker = Eigen::Isometry3d::Identity();
  side.world_from_marker.linear() = yolotag::rotation_from_rpy(M_PI / 2, 0, M_PI / 2 + 0.6);
  side.world_from_marker.translation() = Eigen::Vector3d(3.0, 5.5, 1.0);
  lms.push_back(side);
  auto map = std::make_shared<const yolotag::LandmarkMap>(lms);
  PluginHarness h("plugin: ippe", PluginKind::kSolver, scene::options(scene::mount(), map));
  std::mt19937 rng(37);
  const Eigen::Isometry3d truth = scene::body(2.8, 3.0, 1.0, 90);
  const auto dets = scene::project(*map, *scene::camera(), truth, scene::mount(), 0.0, rng);
  ASSERT_TRUE(std::any_of(dets.begin(), dets.end(), [](const Detection& d) { return d.id == 20; }));
  const PoseEstimate p = solve(h, dets);
  ASSERT_TRUE(p.valid) << p.reason;
  EXPECT_LT(scene::position_error(p, truth), 1e-6);
  EXPECT_EQ(p.marker_ids.size(), dets.size());
}

TEST(Solvers, NeedCameraAndMap) {
  yolotag::testkit::HarnessOptions o;
  EXPECT_THROW(PluginHarness("plugin: epnp", PluginKind::kSolver, o), yolotag::ConfigError);
  EXPECT_THROW(PluginHarness("plugin: ippe\nambiguity_ratio: 0.5", PluginKind::kSolver, scene::options()),
               yolotag::ConfigError);
  EXPECT_THROW(PluginHarness("plugin: ippe\nplanar_fallback: false", PluginKind::kSolver, scene::options()),
               yolotag::ConfigError);  // an epnp-only parameter
}
