include(${CMAKE_CURRENT_LIST_DIR}/../../ros_common/ros.cmake)
yolotag_ros_skip(bag source)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()

yolotag_add_plugin(bag source
  SOURCES bag_source.cpp bag_inventory.cpp bag_recovery.cpp gt_messages.cpp
  LIBRARIES yolotag_ros_common)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_bag_source SOURCES tests/test_bag_source.cpp tests/bag_fixtures.cpp
                          LIBRARIES yolotag_ros_common)
endif()
