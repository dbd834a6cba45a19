# The `yolov8` detector: a YOLOv8 ONNX model run through OpenCV DNN on the CPU, with optional
# full-resolution decoding of each found marker (libapriltag on a crop).
# Decoding, metadata, region decoding (shared apriltag library) and corner refinement are the
# core, which the plugin, its tests and the tools share.
yolotag_add_plugin(yolov8 detector
  CORE_SOURCES src/model_spec.cpp src/onnx_check.cpp src/decode.cpp src/region_decoder.cpp src/corner_refine.cpp
               src/template_fit.cpp src/blurred_marker.cpp
               src/region_tracker.cpp
  LIBRARIES opencv_core opencv_imgproc opencv_dnn yaml-cpp yolotag_apriltag yolotag_common
  TESTS tests/test_yolov8_decode.cpp tests/test_yolov8_regions.cpp tests/test_yolov8_detector.cpp
        tests/test_yolov8_code_reader.cpp tests/test_yolov8_soft_read.cpp tests/test_yolov8_template_fit.cpp
        tests/test_yolov8_agnostic.cpp tests/test_yolov8_real_photographs.cpp
        tests/test_yolov8_tracking.cpp tests/test_yolov8_blurred_read.cpp
  TEST_LIBRARIES opencv_imgcodecs opencv_imgproc yolotag_tag_render yolotag_eval
  TEST_PLUGINS yolotag_source_sim yolotag_solver_pnp yolotag_filter_kalman yolotag_sink_csv)
# The shipped model, loaded when a pipeline gives no `model:` (its sidecar beside it).
set(YOLOV8_SHIPPED_MODEL_NAME yolotag_agnostic.onnx)
target_compile_definitions(yolotag_detector_yolov8 PRIVATE
  YOLOV8_SHIPPED_MODEL="${CMAKE_CURRENT_SOURCE_DIR}/models/${YOLOV8_SHIPPED_MODEL_NAME}"
  YOLOV8_SHIPPED_MODEL_NAME="${YOLOV8_SHIPPED_MODEL_NAME}")

# yolov8-dataset: YOLO pose data sets from any pipeline's source (sim ground truth) or
# detector (auto-labelling of real footage).
add_executable(yolov8-dataset tools/yolov8_dataset.cpp)
target_link_libraries(yolov8-dataset PRIVATE yolotag)
add_dependencies(yolov8-dataset yolotag_sink_yolo_dataset)
yolotag_target_defaults(yolov8-dataset)
yolotag_not_in_sanitizer_trees(yolov8-dataset)
set_target_properties(yolov8-dataset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# yolov8-bench: detectors side by side on the same sim frames, scored against ground truth.
add_executable(yolov8-bench tools/yolov8_bench.cpp)
# Scored by the evaluation library (cli/eval): the one scoring of detections.
target_link_libraries(yolov8-bench PRIVATE yolotag yolotag_eval yolotag_common opencv_core)
yolotag_target_defaults(yolov8-bench)
yolotag_not_in_sanitizer_trees(yolov8-bench)
set_target_properties(yolov8-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# yolov8-bench-images: detectors side by side on still images with ground truth (the frozen
# generalisation set), family by family.
add_executable(yolov8-bench-images tools/yolov8_bench_images.cpp)
target_link_libraries(yolov8-bench-images PRIVATE yolotag yolotag_eval yolotag_common opencv_core opencv_imgcodecs)
yolotag_target_defaults(yolov8-bench-images)
yolotag_not_in_sanitizer_trees(yolov8-bench-images)
set_target_properties(yolov8-bench-images PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# calibrate-blurred-read: the blurred read's acceptance limits, chosen on a validation chunk.
add_executable(calibrate-blurred-read tools/calibrate_blurred_read.cpp)
target_link_libraries(calibrate-blurred-read PRIVATE yolotag yolotag_yolov8_core opencv_core opencv_imgcodecs Eigen3::Eigen)
yolotag_target_defaults(calibrate-blurred-read)
yolotag_not_in_sanitizer_trees(calibrate-blurred-read)
set_target_properties(calibrate-blurred-read PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(YOLOTAG_BUILD_TESTS)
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

# Google Benchmark programs (docs/model.md): bench_template_fit, what one template fit of a
# blurred marker costs; bench_blurred_read, what the blurred read costs, by step. Both render
# their markers with the tests' helpers.
if(YOLOTAG_BUILD_TESTS)
  find_package(benchmark REQUIRED)
  foreach(bench bench_template_fit bench_blurred_read)
    add_executable(${bench} tools/${bench}.cpp)
    target_include_directories(${bench} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    target_link_libraries(${bench} PRIVATE yolotag_yolov8_core benchmark::benchmark)
    yolotag_target_defaults(${bench})
    yolotag_not_in_sanitizer_trees(${bench})
    set_target_properties(${bench} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  endforeach()
endif()
