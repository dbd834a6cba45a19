# The `apriltag` detector: libapriltag through the shared apriltag library (families, corners);
# its core (src/) holds the tracking mode's rules (which crops, which decodes it accepts).
yolotag_add_plugin(apriltag detector
  CORE_SOURCES src/region_search.cpp
  LIBRARIES yolotag_apriltag yolotag_common opencv_imgproc
  TESTS tests/test_apriltag_detector.cpp tests/test_apriltag_tracking.cpp
  TEST_LIBRARIES yolotag_tag_render yolotag_eval
  TEST_PLUGINS yolotag_source_sim yolotag_solver_pnp yolotag_filter_kalman yolotag_sink_csv)

if(YOLOTAG_BUILD_TESTS)
  # Benchmark program (not a test): the whole pipeline beside a bare libapriltag loop.
  add_executable(bench_apriltag_pipeline bench/bench_apriltag_pipeline.cpp)
  target_link_libraries(bench_apriltag_pipeline PRIVATE yolotag yolotag_tag_render opencv_imgcodecs)
  target_compile_definitions(bench_apriltag_pipeline PRIVATE
    YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" YOLOTAG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  yolotag_target_defaults(bench_apriltag_pipeline)
  yolotag_not_in_sanitizer_trees(bench_apriltag_pipeline)
  add_dependencies(bench_apriltag_pipeline yolotag_detector_apriltag yolotag_solver_pnp yolotag_sink_csv
                   yolotag_source_camera)
endif()
