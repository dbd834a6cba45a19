# libFuzzer targets for the parsers and loaders (pipeline YAML + --set through the validator,
# camera_info, map, the eval tools' CSV/TUM readers, the bag source, the yolov8 model loader),
# and their short run in CI. They are built only in the sanitizer tree (-DYOLOTAG_SANITIZE=address
# with clang, see framework/cmake/YolotagSanitizers.cmake), whose libraries are already
# instrumented for ASan + UBSan and libFuzzer's coverage: the targets link those libraries and
# add only -fsanitize=fuzzer (libFuzzer's main).
if(NOT YOLOTAG_FUZZ)
  return()
endif()

function(yolotag_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEPENDS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE yolotag ${ARG_LIBRARIES})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE
    YOLOTAG_FUZZ_PLUGIN_DIR="${YOLOTAG_PLUGIN_BUILD_DIR}"
    YOLOTAG_FUZZ_CONFIG_DIR="${PROJECT_SOURCE_DIR}/pipelines")
  yolotag_target_defaults(fuzz_${name})
  if(ARG_DEPENDS)
    add_dependencies(fuzz_${name} ${ARG_DEPENDS})
  endif()
  set_property(GLOBAL APPEND PROPERTY YOLOTAG_FUZZ_TARGETS ${name})
endfunction()

yolotag_fuzz_target(pipeline)
yolotag_fuzz_target(camera_info)
yolotag_fuzz_target(map)
yolotag_fuzz_target(trajectory LIBRARIES yolotag_eval)
# The yolov8 detector's model loading (its plugin, loaded from the build's plugin folder);
# seeds: corpus/onnx (tiny models made by make_onnx_seeds.py).
yolotag_fuzz_target(onnx LIBRARIES opencv_core DEPENDS yolotag_detector_yolov8)
# The bag source (its plugin); seeds: bags written by rosbag's writer (fuzz_bag_seeds).
if(YOLOTAG_ROS_FOUND)
  yolotag_fuzz_target(bag DEPENDS yolotag_source_bag)
  add_executable(fuzz_bag_seeds fuzz_bag_seeds.cpp)
  target_link_libraries(fuzz_bag_seeds PRIVATE yolotag_ros_testing)
  yolotag_target_defaults(fuzz_bag_seeds)
  add_dependencies(fuzz_bag fuzz_bag_seeds)
endif()
get_property(fuzz_targets GLOBAL PROPERTY YOLOTAG_FUZZ_TARGETS)

# The short run in CI: 6 s per target (the whole test under a minute; the bebop protocol targets'
# test about half a minute). A regression run, not a search: it replays every seed and finding
# and mutates for the rest of the time; run_fuzz_long.sh is the >= 10 min run. fuzz_bag gets few
# mutations (a bag that passes the bag source's file check costs about 1 s in rosbag::Bag's
# constructor; one the check refuses a few ms), but it replays all its seeds and findings
# (tests/fuzz/corpus/bag/) first, whatever the time. -rss_limit_mb and -timeout make unbounded
# memory or a hang a failure.
add_test(NAME test_parser_fuzz_short
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh 6 ${CMAKE_BINARY_DIR}/fuzz_parsers
                 ${CMAKE_BINARY_DIR}/bin ${fuzz_targets})
set_tests_properties(test_parser_fuzz_short PROPERTIES TIMEOUT 300)
