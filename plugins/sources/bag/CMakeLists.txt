# The `bag` source: ROS 1 bags (images, camera_info, ground truth) through the ros1 library.
yolotag_ros_skip(bag source)
if(NOT YOLOTAG_ROS_FOUND)
  return()
endif()
# liblz4 and libbz2: the bag file check (src/bag_file_check.cpp) decompresses each chunk to walk
# its records before rosbag reads them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(YOLOTAG_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(BZip2 REQUIRED)
yolotag_add_plugin(bag source
  CORE_SOURCES src/bag_inventory.cpp src/bag_recovery.cpp src/gt_messages.cpp src/bag_file_check.cpp
  LIBRARIES yolotag_ros1 PkgConfig::YOLOTAG_LZ4 BZip2::BZip2
  TESTS tests/test_bag_source.cpp tests/test_bag_file_check.cpp
  TEST_LIBRARIES yolotag_ros_testing)
