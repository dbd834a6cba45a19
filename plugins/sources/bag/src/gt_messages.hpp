#pragma once
// Ground truth from a bag: the pose messages motion-capture and odometry publishers use.

#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <rosbag/message_instance.h>

namespace yolotag::bag {

// Datatypes read_gt_pose understands.
bool is_gt_datatype(const std::string& datatype);
const char* gt_datatypes_text();  // for messages

struct StampedPose {
  double header_t = 0;  // header.stamp, seconds
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
};

// geometry_msgs/PoseStamped, geometry_msgs/PoseWithCovarianceStamped,
// geometry_msgs/TransformStamped (vicon_bridge) or nav_msgs/Odometry. Throws
// std::invalid_argument for other types or a message that is not a pose.
StampedPose read_gt_pose(const rosbag::MessageInstance& m);

}  // namespace yolotag::bag
