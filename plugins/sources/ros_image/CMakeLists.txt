include(${CMAKE_CURRENT_LIST_DIR}/../../ros_common/ros.cmake)
yolotag_ros_skip(ros_image source)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()

yolotag_add_plugin(ros_image source SOURCES ros_image_source.cpp LIBRARIES yolotag_ros_common)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_ros_image SOURCES tests/test_ros_image.cpp
                          LIBRARIES yolotag_ros_testing)
  set_tests_properties(test_ros_image PROPERTIES RESOURCE_LOCK ros_master TIMEOUT 120)
endif()
