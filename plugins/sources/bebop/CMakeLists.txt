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
  protocol/src/rtcp.cpp
)
target_include_directories(yolotag_bebop_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include)
yolotag_target_defaults(yolotag_bebop_protocol)

# H.264 through libavcodec, and loopback-friendly sockets.
add_library(yolotag_bebop_io STATIC codec/src/h264.cpp net/src/socket.cpp)
target_include_directories(yolotag_bebop_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/codec/include
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/net/include)
target_link_libraries(yolotag_bebop_io PUBLIC PkgConfig::BEBOP_AV opencv_core opencv_imgproc Threads::Threads)
yolotag_target_defaults(yolotag_bebop_io)

# The controller side of the link: discovery, ARNetworkAL session, video receive and decode.
add_library(yolotag_bebop_link STATIC src/link.cpp)
target_include_directories(yolotag_bebop_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_bebop_link PUBLIC yolotag_bebop_protocol yolotag_bebop_io)
yolotag_target_defaults(yolotag_bebop_link)

# The plugin: the source, its navdata as SDK telemetry, and its link as a controller's CommandLink.
yolotag_add_plugin(bebop source CORE_SOURCES src/vehicle_telemetry.cpp src/command_link.cpp
  LIBRARIES yolotag_bebop_link yolotag_vehicle NODELETE
  TESTS tests/test_protocol.cpp tests/test_codec.cpp
  TEST_LIBRARIES yolotag_bebop_protocol yolotag_bebop_io)

# The simulated drone (yolotag-bebop-sim), the loopback tests against it and the speed
# benchmark are in cli/bebop_sim/: they also need the sim source's renderer.

# The five protocol fuzz targets and their short libFuzzer run (5 s each), in the sanitizer
# tree only (-DYOLOTAG_SANITIZE=address with clang: framework/cmake/YolotagSanitizers.cmake),
# where the protocol library is already instrumented for ASan, UBSan and libFuzzer's coverage.
if(YOLOTAG_BUILD_TESTS AND YOLOTAG_FUZZ)
  set(bebop_fuzz_targets arnetworkal discovery rtp arstream1 rtcp)
  foreach(t ${bebop_fuzz_targets})
    add_executable(fuzz_${t} fuzz/fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE yolotag_bebop_protocol)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    yolotag_target_defaults(fuzz_${t})
  endforeach()
  add_test(NAME test_bebop_fuzz_short
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh 5 ${CMAKE_BINARY_DIR}/fuzz ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(test_bebop_fuzz_short PROPERTIES TIMEOUT 300)
endif()
