# yolotag_yolo_format: YOLO pose labels (one box rule) and the dataset split rule.
yolotag_add_shared_library(yolo_format SOURCES src/labels.cpp TESTS tests/test_yolo_format.cpp)
