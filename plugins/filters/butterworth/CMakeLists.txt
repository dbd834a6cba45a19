# The design and running code is a static library so its tests need no plugin loader.
add_library(yolotag_butterworth_core STATIC src/iir_design.cpp src/iir_cascade.cpp)
target_include_directories(yolotag_butterworth_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(yolotag_butterworth_core PRIVATE -Wall -Wextra)

yolotag_add_plugin(butterworth filter SOURCES src/butterworth_filter.cpp LIBRARIES yolotag_butterworth_core)
target_compile_options(yolotag_filter_butterworth PRIVATE -Wall -Wextra)

if(YOLOTAG_BUILD_TESTS)
  yolotag_add_plugin_test(test_butterworth_design SOURCES tests/test_iir_design.cpp
                          LIBRARIES yolotag_butterworth_core)
  yolotag_add_plugin_test(test_butterworth_filter SOURCES tests/test_butterworth_filter.cpp)
endif()

# A tool, not a test: re-filters a csv sink pose file with any filter plugin.
add_executable(refilter_csv tools/refilter_csv.cpp)
target_link_libraries(refilter_csv PRIVATE yolotag)
