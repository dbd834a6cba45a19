# yolotag_apriltag: everything YoloTag knows about libapriltag — the one family table, the
# corner convention, the family's tag images, reading a code through four corners (code_reader)
# — and the one find_package of libapriltag.
# yolotag_tag_render: an exact supersampling renderer of tags at known poses, for tests and
# benchmarks (the detector's and the solvers' tests, the bag round trip).
find_package(apriltag 3.3 REQUIRED CONFIG)
# Global: the targets of this folder are linked from sibling folders (plugins, tools).
set_target_properties(apriltag::apriltag apriltag::apriltag-utils PROPERTIES IMPORTED_GLOBAL TRUE)

yolotag_add_shared_library(apriltag NO_SDK
  SOURCES src/families.cpp src/corner_convention.cpp src/tag_image.cpp src/code_reader.cpp
          src/blurred_code_reader.cpp
  LIBRARIES apriltag::apriltag apriltag::apriltag-utils opencv_core opencv_imgproc
  TESTS tests/test_apriltag_tables.cpp)

add_library(yolotag_tag_render STATIC src/tag_renderer.cpp)
target_link_libraries(yolotag_tag_render PUBLIC yolotag yolotag_apriltag opencv_imgproc opencv_calib3d)
yolotag_target_defaults(yolotag_tag_render)
yolotag_without_fuzz_coverage(yolotag_tag_render)  # a supersampling pixel loop for tests
