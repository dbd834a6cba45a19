include(${CMAKE_CURRENT_LIST_DIR}/../../ros_common/ros.cmake)
yolotag_ros_skip(bag_record sink)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()

# The detection message layout is shared with its tests (and readers in C++).
add_library(yolotag_bag_detections STATIC detections_msg.cpp)
target_include_directories(yolotag_bag_detections PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(yolotag_bag_detections PUBLIC yolotag_ros_common)
set_target_properties(yolotag_bag_detections PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                      CXX_VISIBILITY_PRESET hidden)

yolotag_add_plugin(bag_record sink SOURCES bag_record_sink.cpp
                   LIBRARIES yolotag_bag_detections yolotag_ros_common)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_bag_record SOURCES tests/test_bag_record.cpp
                          LIBRARIES yolotag_bag_detections yolotag_ros_testing)
endif()

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_bag_roundtrip SOURCES tests/test_bag_roundtrip.cpp
                          ${CMAKE_CURRENT_SOURCE_DIR}/../../sources/bag/tests/bag_fixtures.cpp
                          LIBRARIES yolotag_ros_common)
  # Detector + solver poses through record and replay. libapriltag renders the markers; the
  # test needs the apriltag and epnp plugins and reports SKIPPED (to CTest too) without them.
  find_library(YOLOTAG_APRILTAG_LIB apriltag)
  if(YOLOTAG_APRILTAG_LIB)
    yolotag_add_plugin_test(test_bag_pose_roundtrip SOURCES tests/test_bag_pose_roundtrip.cpp
                            tests/tag_frames.cpp LIBRARIES yolotag_ros_common ${YOLOTAG_APRILTAG_LIB})
    set_tests_properties(test_bag_pose_roundtrip PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endif()
endif()
