# The `bag` source: ROS 1 bags (images, camera_info, ground truth) through the ros1 library.
yolotag_ros_skip(bag source)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()
yolotag_add_plugin(bag source
  CORE_SOURCES src/bag_inventory.cpp src/bag_recovery.cpp src/gt_messages.cpp
  LIBRARIES yolotag_ros1
  TESTS tests/test_bag_source.cpp
  TEST_LIBRARIES yolotag_ros_testing)
