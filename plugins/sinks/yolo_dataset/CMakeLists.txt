# The `yolo_dataset` sink: ultralytics pose datasets from any pipeline (labels and splits from
# the shared yolo_format library). NODELETE: its configure() throws ConfigError.
yolotag_add_plugin(yolo_dataset sink
  LIBRARIES yolotag_yolo_format opencv_imgcodecs
  NODELETE
  TESTS tests/test_yolo_dataset.cpp
  TEST_LIBRARIES yolotag_yolo_format yaml-cpp opencv_imgcodecs
  # The end-to-end test feeds it frames from the sim source.
  TEST_PLUGINS yolotag_source_sim)
