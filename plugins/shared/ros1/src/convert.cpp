#include "yolotag/ros1/convert.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace yolotag::ros1 {

ros::Time to_ros_time(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) {
    throw std::invalid_argument("time " + std::to_string(seconds) +
                                " s cannot be a ROS time (must be finite and >= 0)");
  }
  const double whole = std::floor(seconds);
  auto nsec = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<std::int64_t>(whole);
  if (nsec >= 1000000000) {  // rounding carried into the next second
    nsec -= 1000000000;
    ++sec;
  }
  if (sec > static_cast<std::int64_t>(UINT32_MAX)) {
    throw std::invalid_argument("time " + std::to_string(seconds) + " s is past ROS time's range");
  }
  return ros::Time(static_cast<std::uint32_t>(sec), static_cast<std::uint32_t>(nsec));
}

double to_seconds(const ros::Time& time) { return time.sec + 1e-9 * time.nsec; }

namespace {

Eigen::Quaterniond unit_quaternion(double w, double x, double y, double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (!std::isfinite(n) || n < 1e-9) {
    throw std::invalid_argument("orientation quaternion (" + std::to_string(x) + ", " +
                                std::to_string(y) + ", " + std::to_string(z) + ", " +
                                std::to_string(w) + ") is not a rotation");
  }
  return q.normalized();
}

Eigen::Quaterniond rotation_of(const Eigen::Isometry3d& pose) {
  return Eigen::Quaterniond(pose.rotation()).normalized();
}

}  // namespace

geometry_msgs::Pose to_pose_msg(const Eigen::Isometry3d& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.translation().x();
  msg.position.y = pose.translation().y();
  msg.position.z = pose.translation().z();
  const Eigen::Quaterniond q = rotation_of(pose);
  msg.orientation.w = q.w();
  msg.orientation.x = q.x();
  msg.orientation.y = q.y();
  msg.orientation.z = q.z();
  return msg;
}

geometry_msgs::Transform to_transform_msg(const Eigen::Isometry3d& pose) {
  const geometry_msgs::Pose p = to_pose_msg(pose);
  geometry_msgs::Transform msg;
  msg.translation.x = p.position.x;
  msg.translation.y = p.position.y;
  msg.translation.z = p.position.z;
  msg.rotation = p.orientation;
  return msg;
}

Eigen::Isometry3d from_pose_msg(const geometry_msgs::Pose& msg) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = unit_quaternion(msg.orientation.w, msg.orientation.x, msg.orientation.y,
                                  msg.orientation.z)
                      .toRotationMatrix();
  pose.translation() = Eigen::Vector3d(msg.position.x, msg.position.y, msg.position.z);
  if (!pose.translation().allFinite()) throw std::invalid_argument("position is not finite");
  return pose;
}

Eigen::Isometry3d from_transform_msg(const geometry_msgs::Transform& msg) {
  geometry_msgs::Pose p;
  p.position.x = msg.translation.x;
  p.position.y = msg.translation.y;
  p.position.z = msg.translation.z;
  p.orientation = msg.rotation;
  return from_pose_msg(p);
}

boost::array<double, 36> to_covariance_msg(const Eigen::Matrix<double, 6, 6>& covariance) {
  boost::array<double, 36> out{};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out[static_cast<std::size_t>(r * 6 + c)] = covariance(r, c);
  return out;
}

sensor_msgs::CameraInfo to_camera_info(const CameraModel& camera) {
  sensor_msgs::CameraInfo info;
  info.width = static_cast<std::uint32_t>(camera.width());
  info.height = static_cast<std::uint32_t>(camera.height());
  info.distortion_model = "plumb_bob";
  info.D.assign(camera.distortion().begin(), camera.distortion().end());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) info.K[static_cast<std::size_t>(r * 3 + c)] = camera.K()(r, c);
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  // Monocular: P is K with a zero fourth column.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) info.P[static_cast<std::size_t>(r * 4 + c)] = camera.K()(r, c);
  return info;
}

CameraModel from_camera_info(const sensor_msgs::CameraInfo& info) {
  if (info.width == 0 || info.height == 0) {
    throw std::invalid_argument("camera_info has no image size (width " +
                                std::to_string(info.width) + ", height " +
                                std::to_string(info.height) + ")");
  }
  if (info.K[0] <= 0.0 || info.K[4] <= 0.0) {
    throw std::invalid_argument("camera_info K has no focal length (fx " + std::to_string(info.K[0]) +
                                ", fy " + std::to_string(info.K[4]) + ")");
  }
  std::array<double, 5> dist{};
  if (!info.D.empty()) {
    if (info.distortion_model != "plumb_bob" && info.distortion_model != "rational_polynomial") {
      throw std::invalid_argument("camera_info distortion_model '" + info.distortion_model +
                                  "' is not supported (plumb_bob only)");
    }
    if (info.distortion_model == "rational_polynomial") {
      for (std::size_t i = 5; i < info.D.size(); ++i) {
        if (info.D[i] != 0.0) {
          throw std::invalid_argument(
              "camera_info uses rational_polynomial with non-zero k4..k6; only plumb_bob is "
              "supported");
        }
      }
    }
    if (info.D.size() < 4) {
      throw std::invalid_argument("camera_info D has " + std::to_string(info.D.size()) +
                                  " coefficients; plumb_bob needs 5");
    }
    for (std::size_t i = 0; i < 5 && i < info.D.size(); ++i) dist[i] = info.D[i];
  }
  cv::Matx33d K;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K(r, c) = info.K[static_cast<std::size_t>(r * 3 + c)];
  return CameraModel(static_cast<int>(info.width), static_cast<int>(info.height), K, dist,
                     info.header.frame_id.empty() ? "camera" : info.header.frame_id);
}

}  // namespace yolotag::ros1
