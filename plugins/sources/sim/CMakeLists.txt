# The `sim` source: the paper's lab rendered from a simulated Bebop2 flight, with ground truth.
find_package(apriltag REQUIRED)
find_package(JPEG REQUIRED)

# The simulator's logic (trajectories, scene, renderer, sensor model) as a static library that
# the plugin, its tests and its benchmark share.
add_library(yolotag_sim_core STATIC
  src/min_snap.cpp
  src/paths.cpp
  src/flight.cpp
  src/tag_family.cpp
  src/marker_texture.cpp
  src/procedural.cpp
  src/scene.cpp
  src/lens.cpp
  src/renderer.cpp
  src/upsample.cpp
  src/motion_blur.cpp
  src/bt601.cpp
  src/planar_image.cpp
  src/sensor.cpp
  src/jpeg_round_trip.cpp
  src/ground_truth.cpp
  src/realism.cpp
  src/frame_generator.cpp
)
target_include_directories(yolotag_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_sim_core PUBLIC yolotag yaml-cpp opencv_imgcodecs opencv_imgproc JPEG::JPEG apriltag::apriltag
                                              apriltag::apriltag-utils)
# No errno from sqrt, and -O3 (full vectoriser cost model): the per-pixel loops vectorise.
target_compile_options(yolotag_sim_core PRIVATE -Wall -Wextra -fno-math-errno)
set_target_properties(yolotag_sim_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

yolotag_add_plugin(sim source SOURCES sim_source.cpp LIBRARIES yolotag_sim_core)
# Never unloaded: exceptions thrown from configure() are destroyed by code in this library.
target_link_options(yolotag_source_sim PRIVATE -Wl,-z,nodelete)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_sim_min_snap SOURCES tests/test_min_snap.cpp LIBRARIES yolotag_sim_core)
  yolotag_add_plugin_test(test_sim_paths SOURCES tests/test_paths.cpp LIBRARIES yolotag_sim_core)
  yolotag_add_plugin_test(test_sim_camera_planes SOURCES tests/test_camera_planes.cpp LIBRARIES yolotag_sim_core)
  yolotag_add_plugin_test(test_sim_fast_kernels SOURCES tests/test_fast_kernels.cpp LIBRARIES yolotag_sim_core)
  # The same checks on the baseline (SSE2 and scalar) paths that CPUs without AVX2 take.
  add_test(NAME test_sim_fast_kernels_baseline COMMAND test_sim_fast_kernels)
  set_tests_properties(test_sim_fast_kernels_baseline PROPERTIES ENVIRONMENT YOLOTAG_SIM_NO_AVX2=1 TIMEOUT 600)
  yolotag_add_plugin_test(test_sim_render_accuracy SOURCES tests/test_render_accuracy.cpp
                          LIBRARIES yolotag_sim_core apriltag::apriltag)
  add_dependencies(test_sim_render_accuracy yolotag_source_sim)
  yolotag_add_plugin_test(test_sim_source SOURCES tests/test_sim_source.cpp)
  add_dependencies(test_sim_source yolotag_source_sim)
endif()

# Render speed (not a test): build/bin/bench_sim
find_package(benchmark QUIET)
if(YOLOTAG_BUILD_TESTS AND benchmark_FOUND)
  add_executable(bench_sim bench/bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE yolotag_sim_core benchmark::benchmark)
  target_compile_definitions(bench_sim PRIVATE YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Snapshots and path samples for the docs: build/bin/sim_snapshot --help
add_executable(sim_snapshot tools/sim_snapshot.cpp)
target_link_libraries(sim_snapshot PRIVATE yolotag_sim_core)
target_compile_definitions(sim_snapshot PRIVATE YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
