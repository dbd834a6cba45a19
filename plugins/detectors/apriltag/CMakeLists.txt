# The `apriltag` detector: libapriltag through the shared apriltag library (families, corners).
yolotag_add_plugin(apriltag detector
  LIBRARIES yolotag_apriltag opencv_imgproc
  TESTS tests/test_apriltag_detector.cpp
  TEST_LIBRARIES yolotag_tag_render)

if(YOLOTAG_BUILD_TESTS)
  # Benchmark program (not a test): the whole pipeline beside a bare libapriltag loop.
  add_executable(bench_apriltag_pipeline bench/bench_apriltag_pipeline.cpp)
  target_link_libraries(bench_apriltag_pipeline PRIVATE yolotag yolotag_tag_render opencv_imgcodecs)
  target_compile_definitions(bench_apriltag_pipeline PRIVATE
    YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" YOLOTAG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  yolotag_target_defaults(bench_apriltag_pipeline)
  add_dependencies(bench_apriltag_pipeline yolotag_detector_apriltag yolotag_solver_pnp yolotag_sink_csv
                   yolotag_source_camera)
endif()
