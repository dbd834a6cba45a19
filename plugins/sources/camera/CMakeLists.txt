yolotag_add_plugin(camera source SOURCES camera_source.cpp image_list.cpp
                   LIBRARIES opencv_videoio opencv_imgcodecs)
yolotag_add_plugin_test(test_camera_source SOURCES test_camera_source.cpp image_list.cpp
                        LIBRARIES opencv_videoio opencv_imgcodecs)
