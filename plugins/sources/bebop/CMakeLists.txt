# The `bebop` live source (a Parrot Bebop2 over Wi-Fi), the libraries it shares with the
# simulated drone, and `yolotag-bebop-sim` (the drone's side of the protocol on loopback).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BEBOP_AV REQUIRED IMPORTED_TARGET libavcodec libavutil libswscale)

# ARSDK3 wire formats only (no sockets, no threads): what the fuzzers and unit tests exercise.
add_library(yolotag_bebop_protocol STATIC
  protocol/src/arnetworkal.cpp
  protocol/src/commands.cpp
  protocol/src/discovery.cpp
  protocol/src/rtp.cpp
  protocol/src/arstream1.cpp
)
target_include_directories(yolotag_bebop_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include)
target_compile_options(yolotag_bebop_protocol PRIVATE -Wall -Wextra)

# The Bebop2 flight model (attitude loop, thrust/drag, ground contact); the `sim` source will
# fly it in process too, so it depends on Eigen only.
add_library(yolotag_bebop_vehicle STATIC vehicle/src/quadrotor.cpp)
target_include_directories(yolotag_bebop_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vehicle/include)
target_link_libraries(yolotag_bebop_vehicle PUBLIC Eigen3::Eigen)
target_compile_options(yolotag_bebop_vehicle PRIVATE -Wall -Wextra)

# H.264 through libavcodec, and loopback-friendly sockets.
add_library(yolotag_bebop_io STATIC codec/src/h264.cpp net/src/socket.cpp)
target_include_directories(yolotag_bebop_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/net/include)
target_link_libraries(yolotag_bebop_io PUBLIC PkgConfig::BEBOP_AV opencv_core opencv_imgproc Threads::Threads)
target_compile_options(yolotag_bebop_io PRIVATE -Wall -Wextra)

# The controller side of the link: discovery, ARNetworkAL session, video receive and decode.
add_library(yolotag_bebop_link STATIC src/link.cpp)
target_include_directories(yolotag_bebop_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_bebop_link PUBLIC yolotag_bebop_protocol yolotag_bebop_io)
target_compile_options(yolotag_bebop_link PRIVATE -Wall -Wextra)

yolotag_add_plugin(bebop source SOURCES src/bebop_source.cpp LIBRARIES yolotag_bebop_link)
# Never unloaded: exceptions thrown from configure() are destroyed by code in this library.
target_link_options(yolotag_source_bebop PRIVATE -Wl,-z,nodelete)

# The simulated drone.
add_executable(yolotag-bebop-sim sim_drone/main.cpp sim_drone/drone.cpp)
target_link_libraries(yolotag-bebop-sim PRIVATE yolotag_bebop_protocol yolotag_bebop_vehicle yolotag_bebop_io
                                                yolotag_sim_core)
target_compile_definitions(yolotag-bebop-sim PRIVATE YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS yolotag-bebop-sim RUNTIME DESTINATION bin)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_bebop_protocol SOURCES tests/test_protocol.cpp LIBRARIES yolotag_bebop_protocol)
  yolotag_add_plugin_test(test_bebop_vehicle SOURCES tests/test_vehicle.cpp LIBRARIES yolotag_bebop_vehicle)
  yolotag_add_plugin_test(test_bebop_codec SOURCES tests/test_codec.cpp LIBRARIES yolotag_bebop_io yolotag_bebop_protocol)
endif()

if(YOLOTAG_BUILD_TESTS)
  # Loopback tests: spawn build/bin/yolotag-bebop-sim on 127.0.0.1 ports derived from the pid.
  yolotag_add_plugin_test(test_bebop_loopback SOURCES tests/test_loopback.cpp
                          LIBRARIES yolotag_bebop_link yolotag_sim_core)
  add_dependencies(test_bebop_loopback yolotag-bebop-sim)
  set_tests_properties(test_bebop_loopback PROPERTIES TIMEOUT 180)
endif()

if(YOLOTAG_BUILD_TESTS)
  # End to end over loopback through yolotag-run (needs the apriltag, epnp, butterworth, csv
  # and sim plugins and yolotag-eval, all in the default build): ATE against the sim source,
  # and Ctrl-C within 1 s.
  add_test(NAME test_bebop_pipeline
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/pipeline_over_loopback.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_bebop_pipeline PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)
endif()

# Speed figures (not a test): build/bin/bench_bebop; results in docs/bebop.md.
add_executable(bench_bebop bench/bench_bebop.cpp)
target_link_libraries(bench_bebop PRIVATE yolotag_bebop_protocol yolotag_bebop_io yolotag_sim_core)
target_compile_definitions(bench_bebop PRIVATE YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               YOLOTAG_BINARY_DIR="${CMAKE_BINARY_DIR}")

# A short libFuzzer run of the four protocol fuzz targets (about 48 s of fuzzing plus their
# build with clang); skipped where Debian's clang is missing.
find_program(YOLOTAG_CLANGXX clang++)
if(YOLOTAG_BUILD_TESTS AND YOLOTAG_CLANGXX)
  add_test(NAME test_bebop_fuzz_short
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh 12 ${CMAKE_BINARY_DIR}/fuzz)
  set_tests_properties(test_bebop_fuzz_short PROPERTIES TIMEOUT 600 ENVIRONMENT CXX_FUZZ=${YOLOTAG_CLANGXX})
endif()
