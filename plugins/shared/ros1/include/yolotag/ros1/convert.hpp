#pragma once
// Conversions between the framework's types and ROS 1 messages. Poses are REP-103 on both
// sides (x forward, y left, z up; world z up), so a conversion is a change of container,
// never of convention.

#include <Eigen/Geometry>
#include <boost/array.hpp>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>

#include "yolotag/camera_model.hpp"

namespace yolotag::ros1 {

// Seconds <-> ros::Time, rounded to the nanosecond. Throws std::invalid_argument for negative
// or non-finite seconds, which ros::Time cannot hold.
ros::Time to_ros_time(double seconds);
double to_seconds(const ros::Time& time);

geometry_msgs::Pose to_pose_msg(const Eigen::Isometry3d& pose);
geometry_msgs::Transform to_transform_msg(const Eigen::Isometry3d& pose);
// Throws std::invalid_argument when the quaternion is not finite or has zero length; a
// non-unit quaternion is normalised (publishers round them).
Eigen::Isometry3d from_pose_msg(const geometry_msgs::Pose& pose);
Eigen::Isometry3d from_transform_msg(const geometry_msgs::Transform& transform);

// Row-major 6x6 in ROS order (x, y, z, rotation about x, y, z).
boost::array<double, 36> to_covariance_msg(const Eigen::Matrix<double, 6, 6>& covariance);

// camera_info (plumb_bob or an empty model meaning no distortion) <-> CameraModel.
// from_camera_info throws std::invalid_argument naming the bad field.
sensor_msgs::CameraInfo to_camera_info(const CameraModel& camera);
CameraModel from_camera_info(const sensor_msgs::CameraInfo& info);

}  // namespace yolotag::ros1
