if(NOT TARGET apriltag::apriltag)
  find_package(apriltag 3.3 REQUIRED CONFIG)
  # Global, so that other folders' find_package(apriltag) (the sim's) finds the whole export
  # set defined instead of failing on "some (but not all) targets ... already defined".
  set_target_properties(apriltag::apriltag apriltag::apriltag-utils PROPERTIES IMPORTED_GLOBAL TRUE)
endif()

# Family table and corner conversion: shared by the plugin, the test renderer and the benchmark.
add_library(yolotag_apriltag_core STATIC src/families.cpp src/corner_convention.cpp)
target_include_directories(yolotag_apriltag_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_apriltag_core PUBLIC apriltag::apriltag opencv_core)
target_compile_options(yolotag_apriltag_core PRIVATE -Wall -Wextra)

yolotag_add_plugin(apriltag detector SOURCES src/apriltag_detector.cpp LIBRARIES yolotag_apriltag_core opencv_imgproc)
target_compile_options(yolotag_detector_apriltag PRIVATE -Wall -Wextra)

# An exact supersampling renderer of tags at known poses, for tests and benchmarks (other
# plugins' tests use it too: the solvers check poses from rendered images).
add_library(yolotag_tag_render STATIC render/tag_renderer.cpp)
target_include_directories(yolotag_tag_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/render)
target_link_libraries(yolotag_tag_render PUBLIC yolotag yolotag_apriltag_core apriltag::apriltag-utils opencv_imgproc opencv_calib3d)
target_compile_options(yolotag_tag_render PRIVATE -Wall -Wextra)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_apriltag_detector SOURCES tests/test_apriltag_detector.cpp
                          LIBRARIES yolotag_tag_render)
endif()

if(YOLOTAG_BUILD_TESTS)
  # Benchmark program (not a test): the whole pipeline beside a bare libapriltag loop.
  add_executable(bench_apriltag_pipeline bench/bench_apriltag_pipeline.cpp)
  target_link_libraries(bench_apriltag_pipeline PRIVATE yolotag yolotag_tag_render opencv_imgcodecs)
  target_compile_definitions(bench_apriltag_pipeline PRIVATE
    YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" YOLOTAG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(bench_apriltag_pipeline yolotag_detector_apriltag yolotag_solver_epnp yolotag_sink_csv
                   yolotag_source_camera)
endif()
