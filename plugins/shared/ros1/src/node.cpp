#include "yolotag/ros1/node.hpp"

#include <mutex>

#include <ros/master.h>
#include <ros/ros.h>

#include "yolotag/errors.hpp"

namespace yolotag::ros1 {

void ensure_node(const std::string& node_name) {
  // ros::isInitialized() lives in libroscpp, so this holds across plugin libraries too.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  if (!ros::isInitialized()) {
    int argc = 0;
    ros::init(argc, nullptr, node_name,
              ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
  }
  // Without this check the first NodeHandle would block forever "waiting for master".
  if (!ros::master::check()) {
    throw ConfigError("ROS_MASTER_URI",
                      "no ROS master answers at " + ros::master::getURI() +
                          ": start one (`roscore`, or `rosmaster --core -p PORT`) or point "
                          "ROS_MASTER_URI at it");
  }
}

}  // namespace yolotag::ros1
