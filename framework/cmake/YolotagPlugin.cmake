# yolotag_add_plugin(NAME KIND SOURCES... [LIBRARIES ...])
#   Builds one plugin as a MODULE library named yolotag_<kind>_<name>.so into the plugin folder
#   the runtime searches (build tree: build/lib/yolotag/plugins) and installs it there.
#   KIND is one of source, detector, solver, filter, sink.
# The same file is installed with the SDK, so out-of-tree plugins use the same call.
function(yolotag_add_plugin name kind)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(kinds source detector solver filter sink)
  if(NOT kind IN_LIST kinds)
    message(FATAL_ERROR "yolotag_add_plugin(${name}): KIND '${kind}' is not one of ${kinds}")
  endif()
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES ${ARG_UNPARSED_ARGUMENTS})
  endif()
  set(target yolotag_${kind}_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                                             VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET yolotag::sdk)
    target_link_libraries(${target} PRIVATE yolotag::sdk ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE yolotag ${ARG_LIBRARIES})
  endif()
  if(DEFINED YOLOTAG_PLUGIN_BUILD_DIR)
    # In-tree build.
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${YOLOTAG_PLUGIN_BUILD_DIR})
    install(TARGETS ${target} LIBRARY DESTINATION ${YOLOTAG_PLUGIN_SUBDIR})
  else()
    # Out of tree: the user's own plugin folder (pass it with --plugin-path or
    # YOLOTAG_PLUGIN_PATH), installed beside the SDK's plugins on `cmake --install`.
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
    install(TARGETS ${target} LIBRARY DESTINATION lib/yolotag/plugins)
  endif()
endfunction()

# yolotag_add_plugin_test(NAME SOURCES... [LIBRARIES ...]): a GTest executable run by CTest.
function(yolotag_add_plugin_test name)
  # This repository can be built without tests (-DYOLOTAG_BUILD_TESTS=OFF): a plugin's test
  # then adds nothing. Out of tree the variable is unset, and tests build as asked.
  if(DEFINED YOLOTAG_BUILD_TESTS AND NOT YOLOTAG_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES ${ARG_UNPARSED_ARGUMENTS})
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE yolotag GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    YOLOTAG_SOURCE_DIR="${PROJECT_SOURCE_DIR}" YOLOTAG_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} TIMEOUT 600)
endfunction()
