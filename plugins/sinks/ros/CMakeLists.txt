include(${CMAKE_CURRENT_LIST_DIR}/../../ros_common/ros.cmake)
yolotag_ros_skip(ros sink)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()

yolotag_add_plugin(ros sink SOURCES ros_sink.cpp annotate.cpp LIBRARIES yolotag_ros_common)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_ros_sink SOURCES tests/test_ros_sink.cpp
                          LIBRARIES yolotag_ros_testing)
  # Starts its own rosmaster on a free port; the lock keeps live-ROS tests from running
  # side by side on a 2-core CI machine, where their timeouts would get tight.
  set_tests_properties(test_ros_sink PROPERTIES RESOURCE_LOCK ros_master TIMEOUT 120)
  yolotag_add_plugin_test(test_ros_no_master SOURCES tests/test_ros_no_master.cpp
                          LIBRARIES yolotag_ros_testing)
  set_tests_properties(test_ros_no_master PROPERTIES TIMEOUT 60)
endif()
