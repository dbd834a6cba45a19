// Flight paths and attitude: the eights have the published size and speed, rect_eight flies
// its straight segments at constant speed with sharp corners, waypoint files load (or fail
// with a clear message), and the body's attitude follows the yaw mode and the acceleration.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "flight.hpp"
#include "paths.hpp"

namespace ys = yolotag::sim;

namespace {

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};

Box sweep(const ys::Path& path, double dt = 0.01) {
  Box b;
  for (double t = 0; t <= path.lap_duration(); t += dt) b.add(path.derivative(t, 0));
  return b;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(SpiralEight, HasThePublishedShapeSpeedAndStart) {
  const ys::EightShape shape;  // 3.6 m x 3.0 m around (2.84, 3.0) at 0.95 m
  const auto path = ys::make_spiral_eight(shape, 0.4);
  ASSERT_TRUE(path->closed());
  // Starts at the crossing of the eight, passes every waypoint.
  EXPECT_LT((path->derivative(0.0, 0) - Eigen::Vector3d(2.84, 3.0, 0.95)).norm(), 1e-9);
  const auto& poly = path->polynomial();
  for (std::size_t i = 0; i < poly.segment_count(); ++i)
    EXPECT_LT((path->derivative(poly.segment_start(i), 0) - path->waypoints()[i]).norm(), 1e-8);
  // The min-snap curve bulges a little past its waypoints; the extents stay near 3.6 x 3.0.
  const Box b = sweep(*path);
  EXPECT_NEAR(b.hi.x() - b.lo.x(), 3.6, 0.15);
  EXPECT_NEAR(b.hi.y() - b.lo.y(), 3.0, 0.15);
  EXPECT_NEAR(b.lo.z(), 0.95, 1e-9);
  EXPECT_NEAR(b.hi.z(), 0.95, 1e-9);
  // Mean speed = length / lap time = 0.4 m/s.
  double length = 0;
  Eigen::Vector3d prev = path->derivative(0, 0);
  for (double t = 0.005; t <= path->lap_duration(); t += 0.005) {
    const Eigen::Vector3d p = path->derivative(t, 0);
    length += (p - prev).norm();
    prev = p;
  }
  EXPECT_NEAR(length / path->lap_duration(), 0.4, 0.004);
  // It never stops and changes direction all the time: speed stays well above zero.
  double vmin = 1e9, vmax = 0;
  for (double t = 0; t < path->lap_duration(); t += 0.05) {
    vmin = std::min(vmin, path->derivative(t, 1).norm());
    vmax = std::max(vmax, path->derivative(t, 1).norm());
  }
  EXPECT_GT(vmin, 0.15);
  EXPECT_LT(vmax, 0.8);
  // Closed: the end joins the start smoothly (position, velocity, acceleration).
  for (int order = 0; order <= 2; ++order)
    EXPECT_LT((path->derivative(path->lap_duration(), order) - path->derivative(0.0, order)).norm(), 1e-6) << order;
}

TEST(RectEight, FliesStraightSegmentsAtConstantSpeedWithSharpCorners) {
  ys::EightShape shape;
  const double speed = 0.5;
  const auto path = ys::make_rect_eight(shape, speed);
  const Box b = sweep(*path);
  EXPECT_NEAR(b.lo.x(), 2.84 - 1.8, 1e-9);
  EXPECT_NEAR(b.hi.x(), 2.84 + 1.8, 1e-9);
  EXPECT_NEAR(b.lo.y(), 3.0 - 1.5, 1e-9);
  EXPECT_NEAR(b.hi.y(), 3.0 + 1.5, 1e-9);
  ASSERT_EQ(path->segment_count(), 9u);
  // Lap = perimeter / speed: 2 x (1.8 + 3 + 1.8 + 3) ... along the drawn path.
  double perimeter = 0;
  const auto& pts = path->waypoints();
  for (std::size_t i = 0; i < pts.size(); ++i) perimeter += (pts[(i + 1) % pts.size()] - pts[i]).norm();
  EXPECT_NEAR(path->lap_duration(), perimeter / speed, 1e-9);
  // Within every segment, equal time steps cover equal straight distances at `speed`.
  for (std::size_t s = 0; s < path->segment_count(); ++s) {
    const double t0 = path->segment_start(s), t1 = path->segment_start(s + 1);
    const double dt = (t1 - t0) / 20;
    Eigen::Vector3d dir = Eigen::Vector3d::Zero();
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d a = path->derivative(t0 + k * dt + 1e-9, 0), b2 = path->derivative(t0 + (k + 1) * dt - 1e-9, 0);
      EXPECT_NEAR((b2 - a).norm() / (dt - 2e-9), speed, 1e-6) << "segment " << s << " step " << k;
      if (k == 0) dir = (b2 - a).normalized();
      EXPECT_GT((b2 - a).normalized().dot(dir), 1.0 - 1e-9) << "segment " << s << " bends";
    }
    EXPECT_NEAR(path->derivative(0.5 * (t0 + t1), 1).norm(), speed, 1e-12);
    EXPECT_EQ(path->derivative(0.5 * (t0 + t1), 2).norm(), 0.0);
  }
  // Corners are sharp: the direction turns by 90 degrees (or reverses) from one segment to the next.
  for (std::size_t s = 0; s + 1 < path->segment_count(); ++s) {
    const Eigen::Vector3d v0 = path->derivative(path->segment_start(s + 1) - 1e-6, 1).normalized();
    const Eigen::Vector3d v1 = path->derivative(path->segment_start(s + 1) + 1e-6, 1).normalized();
    EXPECT_LT(std::abs(v0.dot(v1)), 1e-9) << "corner after segment " << s;
  }
}

TEST(Waypoints, LoadsAFileAndFliesMinSnapThroughIt) {
  const auto file = write_file("ys_waypoints_ok.yaml",
                               "closed: false\nwaypoints:\n  - [1.0, 2.0, 0.9]\n  - [2.0, 3.0, 1.0]\n  - [3.5, 2.5, 1.1]\n");
  const ys::WaypointFile w = ys::load_waypoint_file(file);
  ASSERT_EQ(w.points.size(), 3u);
  EXPECT_FALSE(w.closed);
  const auto path = ys::make_waypoint_path(w, 0.3);
  EXPECT_FALSE(path->closed());
  EXPECT_LT((path->derivative(0, 0) - w.points[0]).norm(), 1e-9);
  EXPECT_LT((path->derivative(path->lap_duration(), 0) - w.points[2]).norm(), 1e-9);
  EXPECT_LT(path->derivative(0, 1).norm(), 1e-9);  // starts and ends at rest
  EXPECT_LT(path->derivative(path->lap_duration(), 1).norm(), 1e-9);
}

TEST(Waypoints, BadFilesFailWithTheFileAndTheProblem) {
  const auto missing = std::filesystem::temp_directory_path() / "ys_no_such_file.yaml";
  EXPECT_THROW(ys::load_waypoint_file(missing), std::runtime_error);
  const auto no_list = write_file("ys_waypoints_nolist.yaml", "closed: true\n");
  try {
    ys::load_waypoint_file(no_list);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ys_waypoints_nolist.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("waypoints"), std::string::npos) << e.what();
  }
  const auto bad_point = write_file("ys_waypoints_bad.yaml", "waypoints:\n  - [1, 2, 3]\n  - [1, 2]\n  - [2, 2, 1]\n");
  try {
    ys::load_waypoint_file(bad_point);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1"), std::string::npos) << e.what();
  }
  const auto too_few = write_file("ys_waypoints_few.yaml", "closed: true\nwaypoints: [[1, 2, 1], [2, 2, 1]]\n");
  EXPECT_THROW(ys::load_waypoint_file(too_few), std::runtime_error);
}

TEST(Flight, FixedYawFacesTheWallAndTiltFollowsAcceleration) {
  ys::FlightOptions o;  // yaw 90 deg: body x towards +y
  ys::Flight flight(ys::make_spiral_eight(ys::EightShape{}, 0.6), o);
  for (double t = 0; t < flight.lap_duration(); t += 0.37) {
    const Eigen::Isometry3d pose = flight.world_from_body(t);
    const Eigen::Vector3d x_b = pose.linear().col(0), z_b = pose.linear().col(2);
    // Heading of body x is +90 degrees.
    EXPECT_NEAR(std::atan2(x_b.y(), x_b.x()), M_PI / 2, 1e-9) << t;
    // Thrust axis along a + g: a quadrotor tilts into the acceleration.
    const Eigen::Vector3d a = flight.path().derivative(t, 2);
    const Eigen::Vector3d thrust = (a + Eigen::Vector3d(0, 0, 9.81)).normalized();
    EXPECT_LT((z_b - thrust).norm(), 1e-9) << t;
  }
}

TEST(Flight, LookAtAndVelocityYawModes) {
  ys::FlightOptions look;
  look.yaw_mode = ys::YawMode::kLookAt;
  look.look_at = Eigen::Vector3d(2.84, 6.0, 0.724);
  look.tilt_from_acceleration = false;
  ys::Flight f1(ys::make_spiral_eight(ys::EightShape{}, 0.4), look);
  ys::FlightOptions vel = look;
  vel.yaw_mode = ys::YawMode::kVelocity;
  ys::Flight f2(ys::make_spiral_eight(ys::EightShape{}, 0.4), vel);
  for (double t = 0; t < f1.lap_duration(); t += 1.1) {
    const Eigen::Isometry3d p1 = f1.world_from_body(t);
    const Eigen::Vector3d to_target = (look.look_at - p1.translation()).normalized();
    const Eigen::Vector3d x1 = p1.linear().col(0);
    EXPECT_NEAR(std::atan2(x1.y(), x1.x()), std::atan2(to_target.y(), to_target.x()), 1e-9);
    const Eigen::Vector3d v = f2.path().derivative(t, 1);
    const Eigen::Vector3d x2 = f2.world_from_body(t).linear().col(0);
    EXPECT_NEAR(std::atan2(x2.y(), x2.x()), std::atan2(v.y(), v.x()), 1e-9);
    EXPECT_NEAR(x1.z(), 0.0, 1e-12);  // no tilt requested
  }
}

TEST(Flight, VibrationHasTheRequestedRmsAndIsDeterministic) {
  ys::FlightOptions o;
  o.tilt_from_acceleration = false;
  o.vibration_rad = 0.5 * M_PI / 180;
  o.vibration_m = 0.002;
  o.seed = 11;
  ys::Flight a(ys::make_rect_eight(ys::EightShape{}, 0.4), o), b(ys::make_rect_eight(ys::EightShape{}, 0.4), o);
  o.seed = 12;
  ys::Flight c(ys::make_rect_eight(ys::EightShape{}, 0.4), o);
  double sum_angle2 = 0, sum_pos2 = 0, differs = 0;
  int n = 0;
  for (double t = 0; t < 20.0; t += 0.001, ++n) {
    const Eigen::Isometry3d pa = a.world_from_body(t), nominal = a.nominal_world_from_body(t);
    const Eigen::AngleAxisd d(nominal.linear().transpose() * pa.linear());
    sum_angle2 += d.angle() * d.angle();
    sum_pos2 += (pa.translation() - nominal.translation()).squaredNorm();
    EXPECT_EQ(pa.matrix(), b.world_from_body(t).matrix());
    differs += (pa.matrix() - c.world_from_body(t).matrix()).norm();
  }
  // Three axes of RMS r each: the rotation angle's RMS is sqrt(3) r.
  EXPECT_NEAR(std::sqrt(sum_angle2 / n), std::sqrt(3.0) * o.vibration_rad, 0.15 * std::sqrt(3.0) * o.vibration_rad);
  EXPECT_NEAR(std::sqrt(sum_pos2 / n), std::sqrt(3.0) * o.vibration_m, 0.15 * std::sqrt(3.0) * o.vibration_m);
  EXPECT_GT(differs, 0.0);
}
