#pragma once
// One roscpp node per process, shared by every ROS plugin loaded into it (ros::init may run
// only once). The runtime owns SIGINT, so roscpp installs no handler of its own.

#include <string>

namespace yolotag::ros1 {

// Initialises roscpp on the first call (with `node_name`, made anonymous so two runs do not
// kick each other off the master) and checks that the master answers. Throws
// yolotag::ConfigError (key ROS_MASTER_URI) naming the URI when no master answers.
void ensure_node(const std::string& node_name);

}  // namespace yolotag::ros1
