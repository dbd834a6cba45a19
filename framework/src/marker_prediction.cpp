#include "yolotag/marker_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "yolotag/geometry.hpp"

namespace yolotag {

namespace {

std::string seconds(double s) {
  std::ostringstream o;
  o.precision(3);
  o << s << " s";
  return o.str();
}

// Standard deviations of the pose's position (m) and angles (rad): the largest variance of
// each block of its covariance, or the options' defaults without one.
void pose_sigmas(const PoseEstimate& pose, const PredictionOptions& o, double* position, double* angle) {
  *position = o.position_sigma;
  *angle = o.angle_sigma;
  if (!pose.covariance) return;
  const auto& c = *pose.covariance;
  const double p = std::max({c(0, 0), c(1, 1), c(2, 2)});
  const double a = std::max({c(3, 3), c(4, 4), c(5, 5)});
  if (std::isfinite(p) && p >= 0) *position = std::sqrt(p);
  if (std::isfinite(a) && a >= 0) *angle = std::sqrt(a);
}

}  // namespace

const PredictedMarker* MarkerPrediction::find(int id) const {
  for (const auto& m : markers)
    if (m.id == id) return &m;
  return nullptr;
}

bool agrees_with_prediction(int id, const std::array<cv::Point2d, 4>& corners, const MarkerPrediction& prediction) {
  const PredictedMarker* m = prediction.find(id);
  if (m == nullptr) return false;
  const cv::Rect2d region(m->region);
  for (const auto& c : corners) {
    // Rect2d::contains is half-open; the region's last pixel column and row count as inside.
    if (c.x < region.x || c.y < region.y || c.x > region.x + region.width - 1 || c.y > region.y + region.height - 1)
      return false;
  }
  return true;
}

MarkerPrediction predict_markers(const MotionState& motion, double t, const CameraModel& camera,
                                 const LandmarkMap& map, const Eigen::Isometry3d& body_from_camera,
                                 const PredictionOptions& o) {
  MarkerPrediction out;
  out.age_s = t - motion.pose.t;
  if (!motion.pose.valid) {
    out.reason = "no good pose";
    return out;
  }
  if (out.age_s > o.max_age_s || out.age_s < 0) {
    out.reason = "last good pose " + seconds(out.age_s) + " old (max_age " + seconds(o.max_age_s) + ")";
    return out;
  }
  const double dt = out.age_s;

  // Constant velocity in x, y, z and yaw; roll and pitch held.
  const PoseXyzYaw v = motion.pose.xyz_yaw();
  const PoseXyzYaw next{v.x + motion.rate(0) * dt, v.y + motion.rate(1) * dt, v.z + motion.rate(2) * dt,
                        wrap_angle(v.yaw + motion.rate(3) * dt)};
  const Eigen::Isometry3d world_from_camera = with_xyz_yaw(motion.pose.world_from_body, next) * body_from_camera;
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();

  // The pose's error at time t: its own, plus the unknown change of velocity and angular rate
  // over the age (independent, so their variances add).
  double sigma_p = 0, sigma_a = 0;
  pose_sigmas(motion.pose, o, &sigma_p, &sigma_a);
  sigma_p = std::hypot(sigma_p, o.velocity_sigma * dt);
  sigma_a = std::hypot(sigma_a, o.rate_sigma * dt);
  const double f = std::max(camera.fx(), camera.fy());

  out.full_search = false;
  const cv::Rect image(0, 0, camera.width(), camera.height());
  for (const Landmark& lm : map.landmarks()) {
    // Facing away from the camera: its printed face cannot be seen.
    const Eigen::Vector3d normal = lm.world_from_marker.linear().col(2);
    const Eigen::Vector3d to_camera = world_from_camera.translation() - lm.world_from_marker.translation();
    if (normal.dot(to_camera) <= 0) continue;

    // The square's corners and the outer corners of its quiet zone.
    const auto square = lm.world_corners();
    const double grow = 1.0 + 2.0 * o.quiet_zone;
    const Eigen::Vector3d centre = lm.world_from_marker.translation();
    PredictedMarker pm;
    pm.id = lm.id;
    int behind = 0, outside = 0;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18, radius = 0;
    for (int k = 0; k < 4; ++k) {
      for (int outer = 0; outer < 2; ++outer) {
        const Eigen::Vector3d w = outer ? Eigen::Vector3d(centre + grow * (square[k] - centre)) : square[k];
        const Eigen::Vector3d c = camera_from_world * w;
        cv::Point2d px;
        if (!camera.project(c, &px)) {
          ++behind;
          continue;
        }
        // Pixel displacement of one sigma: a translation moves a point by f * dp / depth, a
        // rotation by about f * (1 + r^2) * da (r: the point's distance from the axis in
        // normalised coordinates).
        const double xn = c.x() / c.z(), yn = c.y() / c.z();
        const double r = o.sigma_count * (f * sigma_p / c.z() + f * (1.0 + xn * xn + yn * yn) * sigma_a);
        radius = std::max(radius, r);
        x0 = std::min(x0, px.x); x1 = std::max(x1, px.x);
        y0 = std::min(y0, px.y); y1 = std::max(y1, px.y);
        if (!outer) {
          pm.corners[k] = px;
          if (px.x < o.border_px || px.y < o.border_px || px.x > camera.width() - 1 - o.border_px ||
              px.y > camera.height() - 1 - o.border_px)
            ++outside;
        }
      }
    }
    if (behind == 8) continue;  // wholly behind the camera
    pm.radius_px = radius + o.margin_px;
    const cv::Rect box(static_cast<int>(std::floor(x0 - pm.radius_px)), static_cast<int>(std::floor(y0 - pm.radius_px)),
                       0, 0);
    cv::Rect region = box;
    region.width = static_cast<int>(std::ceil(x1 + pm.radius_px)) - box.x + 1;
    region.height = static_cast<int>(std::ceil(y1 + pm.radius_px)) - box.y + 1;
    pm.region = region & image;
    if (behind > 0) {
      // Partly behind the camera: the projection says nothing reliable about the rest.
      if (!out.full_search) out.reason = "marker " + std::to_string(lm.id) + " partly behind the camera";
      out.full_search = true;
      continue;
    }
    if (pm.region.area() == 0) continue;  // wholly out of view, even with the uncertainty
    // At the border, or outside it but within the uncertainty: entering or leaving the view.
    // Its clipped region is where it can appear; a miss there is no surprise.
    pm.in_view = outside == 0;
    out.markers.push_back(pm);
  }
  return out;
}

MarkerPredictor::MarkerPredictor(std::shared_ptr<const CameraModel> camera, std::shared_ptr<const LandmarkMap> map,
                                 const Eigen::Isometry3d& body_from_camera, PredictionOptions options)
    : camera_(std::move(camera)), map_(std::move(map)), body_from_camera_(body_from_camera), options_(options) {}

void MarkerPredictor::observe(const PoseEstimate& pose) {
  if (!pose.valid) return;
  before_ = std::move(last_);
  last_ = pose;
}

MarkerPrediction MarkerPredictor::predict(double t) const {
  MarkerPrediction none;
  if (!last_) {
    none.reason = "no pose yet";
    return none;
  }
  MotionState motion;
  motion.pose = *last_;
  if (last_->velocity) {
    motion.rate = *last_->velocity;
  } else {
    // Constant velocity from the last two valid poses, when they are close enough in time.
    const double gap = before_ ? last_->t - before_->t : 0.0;
    if (!before_ || gap <= 0 || gap > options_.max_age_s) {
      none.age_s = t - last_->t;
      none.reason = "no velocity yet (one pose since the start or a loss)";
      return none;
    }
    const PoseXyzYaw a = before_->xyz_yaw(), b = last_->xyz_yaw();
    motion.rate = Eigen::Vector4d((b.x - a.x) / gap, (b.y - a.y) / gap, (b.z - a.z) / gap,
                                  wrap_angle(b.yaw - a.yaw) / gap);
  }
  return predict_markers(motion, t, *camera_, *map_, body_from_camera_, options_);
}

}  // namespace yolotag
