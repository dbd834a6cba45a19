# yolotag_common: box and IoU, summary statistics, the CSV reader and JSON (nlohmann-json)
# shared by plugins, tools and the evaluation library.
find_package(nlohmann_json 3.10 REQUIRED)
yolotag_add_shared_library(common NO_SDK
  SOURCES src/input_error.cpp src/csv.cpp src/stats.cpp src/json.cpp
  LIBRARIES nlohmann_json::nlohmann_json opencv_core
  TESTS tests/test_common.cpp)
