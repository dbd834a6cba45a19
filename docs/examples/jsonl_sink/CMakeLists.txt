# An out-of-tree YoloTag plugin: builds against the installed SDK only.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<yolotag install prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(yolotag_jsonl_sink LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(yolotag 0.1 REQUIRED)

# One call: builds yolotag_sink_jsonl.so into build/plugins/.
yolotag_add_plugin(jsonl sink SOURCES jsonl_sink.cpp)

# Its test runs the plugin from a YAML snippet with the SDK's test kit.
enable_testing()
find_package(GTest REQUIRED)
add_executable(test_jsonl_sink test_jsonl_sink.cpp)
target_link_libraries(test_jsonl_sink PRIVATE yolotag::sdk GTest::gtest_main)
target_compile_definitions(test_jsonl_sink PRIVATE PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins")
add_test(NAME test_jsonl_sink COMMAND test_jsonl_sink)
