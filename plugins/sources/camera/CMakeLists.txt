# The `camera` source: a V4L2 device, a video file or an image list through OpenCV.
yolotag_add_plugin(camera source
  CORE_SOURCES src/image_list.cpp
  LIBRARIES opencv_videoio opencv_imgcodecs
  TESTS tests/test_camera_source.cpp)
