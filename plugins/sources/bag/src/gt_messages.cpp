#include "gt_messages.hpp"

#include <stdexcept>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>

#include "yolotag/ros1/convert.hpp"

namespace yolotag::bag {

bool is_gt_datatype(const std::string& t) {
  return t == "geometry_msgs/PoseStamped" || t == "geometry_msgs/PoseWithCovarianceStamped" ||
         t == "geometry_msgs/TransformStamped" || t == "nav_msgs/Odometry";
}

const char* gt_datatypes_text() {
  return "geometry_msgs/PoseStamped, geometry_msgs/PoseWithCovarianceStamped, "
         "geometry_msgs/TransformStamped, nav_msgs/Odometry";
}

StampedPose read_gt_pose(const rosbag::MessageInstance& m) {
  StampedPose out;
  if (auto p = m.instantiate<geometry_msgs::PoseStamped>()) {
    out.header_t = ros1::to_seconds(p->header.stamp);
    out.world_from_body = ros1::from_pose_msg(p->pose);
  } else if (auto c = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>()) {
    out.header_t = ros1::to_seconds(c->header.stamp);
    out.world_from_body = ros1::from_pose_msg(c->pose.pose);
  } else if (auto t = m.instantiate<geometry_msgs::TransformStamped>()) {
    out.header_t = ros1::to_seconds(t->header.stamp);
    out.world_from_body = ros1::from_transform_msg(t->transform);
  } else if (auto o = m.instantiate<nav_msgs::Odometry>()) {
    out.header_t = ros1::to_seconds(o->header.stamp);
    out.world_from_body = ros1::from_pose_msg(o->pose.pose);
  } else {
    throw std::invalid_argument("message type " + m.getDataType() + " is not a pose (" +
                                gt_datatypes_text() + ")");
  }
  return out;
}

}  // namespace yolotag::bag
