# Not a plugin: the static library the `epnp` and `ippe` solvers share (correspondences,
# consensus, PnP candidates, LM refinement, ambiguity rule, gating, covariance).
add_library(yolotag_pnp_common STATIC
  correspondences.cpp
  camera_pose.cpp
  projection.cpp
  pose_candidates.cpp
  consensus.cpp
  covariance.cpp
  pnp_solver.cpp)
target_include_directories(yolotag_pnp_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(yolotag_pnp_common PUBLIC yolotag opencv_calib3d)
target_compile_options(yolotag_pnp_common PRIVATE -Wall -Wextra)

if(YOLOTAG_BUILD_TESTS)
  # Solver behaviour on synthetic noisy corners (both methods) and on rendered images.
  yolotag_add_plugin_test(test_pnp_solvers SOURCES tests/test_synthetic_corners.cpp
                          tests/test_rendered_markers.cpp LIBRARIES yolotag_pnp_common yolotag_tag_render)
endif()

if(YOLOTAG_BUILD_TESTS)
  find_package(benchmark REQUIRED)
  add_executable(bench_pnp_solve bench/bench_pnp_solve.cpp)
  target_link_libraries(bench_pnp_solve PRIVATE yolotag benchmark::benchmark)
  target_compile_definitions(bench_pnp_solve PRIVATE YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_pnp_solve yolotag_solver_epnp yolotag_solver_ippe)
endif()
