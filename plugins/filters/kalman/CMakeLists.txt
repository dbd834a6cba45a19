# The filter and smoother are a static library (src/) so the tests and the tuning tool use the
# same code as the plugin without the plugin loader.
add_library(yolotag_kalman_core STATIC src/kalman_core.cpp)
target_include_directories(yolotag_kalman_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(yolotag_kalman_core PUBLIC Eigen3::Eigen)
target_compile_options(yolotag_kalman_core PRIVATE -Wall -Wextra)
set_target_properties(yolotag_kalman_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

yolotag_add_plugin(kalman filter SOURCES plugin.cpp LIBRARIES yolotag_kalman_core)
target_compile_options(yolotag_filter_kalman PRIVATE -Wall -Wextra)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_kalman_core SOURCES tests/test_kalman_core.cpp
                          LIBRARIES yolotag_kalman_core)
  yolotag_add_plugin_test(test_kalman_filter SOURCES tests/test_kalman_filter.cpp
                          LIBRARIES yolotag_kalman_core)
endif()

# Fits the noise parameters to one recorded run (record_path) and prints a filter YAML block.
add_executable(kalman_tune tools/kalman_tune.cpp)
target_link_libraries(kalman_tune PRIVATE yolotag_kalman_core yolotag_eval)
target_compile_options(kalman_tune PRIVATE -Wall -Wextra)
