# The `yolov8` detector: a YOLOv8 ONNX model run through OpenCV DNN on the CPU.
add_executable(yolov8-dataset tools/yolov8_dataset.cpp)
target_link_libraries(yolov8-dataset PRIVATE yolotag opencv_imgcodecs)
set_target_properties(yolov8-dataset PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
