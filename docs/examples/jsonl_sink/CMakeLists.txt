# An out-of-tree YoloTag plugin: builds against the installed SDK only.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<yolotag install prefix> && cmake --build build
cmake_minimum_required(VERSION 3.22)
project(yolotag_jsonl_sink LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(yolotag 0.1 REQUIRED)
enable_testing()
find_package(GTest REQUIRED)

# One call, the same as in-tree plugins use: builds yolotag_sink_jsonl.so (plugin.cpp) into
# build/plugins/ and its test, which runs the plugin from a YAML snippet with the SDK's test kit.
yolotag_add_plugin(jsonl sink TESTS tests/test_jsonl_sink.cpp)
