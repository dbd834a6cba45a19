// Issue 13, point 5: numbers that cannot be wrong quietly. Over many degenerate inputs (a marker
// seen edge-on, all corners on one line, identical corners, NaN/inf/huge corners, corners of one
// marker scaled to a point, random corners) the solvers never emit a valid pose with a NaN or
// infinite field, and every invalid pose says why. A frame of another size than the calibration
// is refused, not solved.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "yolotag/errors.hpp"
#include "yolotag/pose_rules.hpp"
#include "yolotag/pnp/test_scene.hpp"

using yolotag::Detection;
using yolotag::Frame;
using yolotag::PluginKind;
using yolotag::PoseEstimate;
using yolotag::testkit::PluginHarness;

namespace {

// One degenerate case: `kind` picks the defect, `rng` its details. Starts from the markers seen
// from a pose in the room so that ids and the other markers are plausible.
std::vector<Detection> degenerate(int kind, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // The last argument's draw first: the order gcc gave the draws as one call's arguments (C++
  // leaves it open), so that clang draws the same cases.
  const double yaw = u(rng), z = u(rng), y = u(rng), x = u(rng);
  const Eigen::Isometry3d truth = scene::body(1.5 + 3 * x, 2.0 + 2.5 * y, 0.8 + 0.4 * z, 75 + 30 * yaw);
  std::vector<Detection> d = scene::project(*scene::wall(), *scene::camera(), truth, scene::mount(), 0.0, rng);
  if (d.empty()) return d;
  Detection& m = d[static_cast<std::size_t>(rng() % d.size())];
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const cv::Point2d c0 = m.corners[0];
  switch (kind) {
    case 0:  // all corners identical
      for (auto& c : m.corners) c = c0;
      break;
    case 1:  // all corners on one line (a marker edge-on)
      for (int i = 0; i < 4; ++i) m.corners[i] = c0 + cv::Point2d(10.0 * i, 3.0 * i);
      break;
    case 2:  // edge-on with the real corner order: the square squashed to a segment
      for (auto& c : m.corners) c.y = c0.y;
      break;
    case 3:  // a NaN corner
      m.corners[rng() % 4].x = nan;
      break;
    case 4:  // an infinite corner
      m.corners[rng() % 4].y = (rng() % 2) ? inf : -inf;
      break;
    case 5:  // huge corners
      for (auto& c : m.corners) c *= 1e300;
      break;
    case 6:  // one marker scaled to a point (every marker then, too)
      for (auto& det : d)
        for (auto& c : det.corners) c = det.corners[0] + (c - det.corners[0]) * 1e-12;
      break;
    case 7:  // random corners anywhere, even far outside the image
      for (auto& c : m.corners) {
        const double y = u(rng), x = u(rng);  // y first, as above
        c = cv::Point2d(-1e4 + 2e4 * x, -1e4 + 2e4 * y);
      }
      break;
    case 8:  // every detection the same corners (one marker claimed by every id)
      for (auto& det : d) det.corners = m.corners;
      break;
    default:  // a single marker, identical corners, only one seen
      d = {m};
      for (auto& c : d[0].corners) c = c0;
  }
  return d;
}

class Degenerate : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Degenerate, NoValidPoseHasANonFiniteFieldAndEveryInvalidOneSaysWhy) {
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  std::mt19937 rng(13);
  int valid = 0, invalid = 0;
  for (int round = 0; round < 40; ++round) {
    for (int kind = 0; kind < 10; ++kind) {
      Frame f;
      f.t = 0.05 * (round * 10 + kind);
      const PoseEstimate p = h.solve(f, degenerate(kind, rng));
      if (p.valid) {
        ++valid;
        EXPECT_TRUE(yolotag::is_finite(p)) << "kind " << kind << " round " << round;
        EXPECT_TRUE(p.world_from_body.matrix().allFinite());
        EXPECT_TRUE(std::isfinite(p.reprojection_error_px));
        if (p.covariance) {
          EXPECT_TRUE(p.covariance->allFinite());
        }
      } else {
        ++invalid;
        EXPECT_FALSE(p.reason.empty()) << "kind " << kind << " round " << round;
      }
    }
  }
  // The cases that leave good markers beside the broken one still give poses.
  EXPECT_GT(valid, 0);
  EXPECT_GT(invalid, 0);
}

TEST_P(Degenerate, AFrameOfAnotherSizeThanTheCalibrationIsRefused) {
  PluginHarness h(std::string("plugin: ") + GetParam(), PluginKind::kSolver, scene::options());
  std::mt19937 rng(1);
  const auto dets = scene::project(*scene::wall(), *scene::camera(), scene::body(2.8, 3.0, 1.0, 90), scene::mount(), 0.0, rng);
  Frame f;
  f.image = cv::Mat(480, 856, CV_8UC1, cv::Scalar(0));  // the calibration's size: solved
  EXPECT_TRUE(h.solve(f, dets).valid);
  f.image = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));
  f.seq = 7;
  try {
    h.solve(f, dets);
    FAIL() << "a 640x480 frame was solved with an 856x480 calibration";
  } catch (const yolotag::StageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("frame 7: the image is 640x480 px but the calibration"), std::string::npos) << m;
    EXPECT_NE(m.find("856x480"), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(EpnpAndIppe, Degenerate, ::testing::Values("epnp", "ippe"));
