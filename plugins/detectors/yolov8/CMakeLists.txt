# The `yolov8` detector: a YOLOv8 ONNX model run through OpenCV DNN on the CPU, with optional
# full-resolution decoding of each found marker (libapriltag on a crop).
# libapriltag by its plain name: its CMake package cannot be imported twice in one build
# (apriltagTargets.cmake fails with "Some (but not all) targets ... already defined" when
# another plugin folder imports it too).

# Decoding, metadata, region decoding and corner refinement: a static library that the plugin,
# its tests and the tools share.
add_library(yolov8_core STATIC src/model_spec.cpp src/decode.cpp src/region_decoder.cpp src/corner_refine.cpp)
target_include_directories(yolov8_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolov8_core PUBLIC opencv_core opencv_imgproc yaml-cpp apriltag)
target_compile_options(yolov8_core PRIVATE -Wall -Wextra)
set_target_properties(yolov8_core PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)

yolotag_add_plugin(yolov8 detector SOURCES yolov8_detector.cpp LIBRARIES yolov8_core opencv_dnn)

# yolov8-dataset: YOLO pose data sets from any pipeline's source (sim ground truth) or
# detector (auto-labelling of real footage).
add_executable(yolov8-dataset tools/yolov8_dataset.cpp)
target_link_libraries(yolov8-dataset PRIVATE yolotag opencv_imgcodecs)
set_target_properties(yolov8-dataset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# yolov8-bench: detectors side by side on the same sim frames, scored against ground truth.
add_executable(yolov8-bench tools/yolov8_bench.cpp)
target_link_libraries(yolov8-bench PRIVATE yolotag opencv_core)
set_target_properties(yolov8-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_yolov8_decode SOURCES tests/test_yolov8_decode.cpp LIBRARIES yolov8_core)
  yolotag_add_plugin_test(test_yolov8_regions SOURCES tests/test_yolov8_regions.cpp
                          LIBRARIES yolov8_core opencv_imgcodecs)
  yolotag_add_plugin_test(test_yolov8_detector SOURCES tests/test_yolov8_detector.cpp
                          LIBRARIES opencv_imgcodecs opencv_imgproc)
  # The training smoke test needs Debian's torch (and onnx for the export check).
  execute_process(COMMAND /usr/bin/python3 -c "import torch, onnx, cv2"
                  RESULT_VARIABLE _yolov8_torch OUTPUT_QUIET ERROR_QUIET)
  if(_yolov8_torch EQUAL 0)
    add_test(NAME test_yolov8_train_smoke COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train/smoke_test.py)
    set_tests_properties(test_yolov8_train_smoke PROPERTIES TIMEOUT 180)
  else()
    message(STATUS "yolov8: /usr/bin/python3 has no torch/onnx: the training smoke test is not registered")
  endif()
endif()
