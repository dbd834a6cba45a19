# The `yolo_dataset` sink: ultralytics pose datasets from any pipeline.
add_library(yolotag_yolo_labels STATIC src/yolo_labels.cpp)
target_include_directories(yolotag_yolo_labels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_yolo_labels PUBLIC yolotag)
target_compile_options(yolotag_yolo_labels PRIVATE -Wall -Wextra)
set_target_properties(yolotag_yolo_labels PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

yolotag_add_plugin(yolo_dataset sink SOURCES yolo_dataset_sink.cpp LIBRARIES yolotag_yolo_labels opencv_imgcodecs)
# Never unloaded: an exception thrown here (ConfigError from configure) is destroyed by code
# emitted in this library (the SDK's error classes have inline destructors), so the library
# must outlive it even when the loader drops it while unwinding.
target_link_options(yolotag_sink_yolo_dataset PRIVATE -Wl,-z,nodelete)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_yolo_dataset SOURCES tests/test_yolo_dataset.cpp
                          LIBRARIES yolotag_yolo_labels yaml-cpp opencv_imgcodecs)
  # The end-to-end test feeds it frames from the sim source.
  add_dependencies(test_yolo_dataset yolotag_sink_yolo_dataset yolotag_source_sim)
endif()
