# The tools link only the runtime library: every plugin is loaded with dlopen at run time.
add_executable(yolotag-run yolotag_run.cpp)
target_link_libraries(yolotag-run PRIVATE yolotag)
yolotag_target_defaults(yolotag-run)
install(TARGETS yolotag-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plugin READMEs' parameter tables are generated from the schemas (yolotag-run --describe
# NAME --markdown); this test fails when one is not current. Regenerate them with
#   cli/plugin_readmes.py --runner build/bin/yolotag-run
if(YOLOTAG_BUILD_TESTS)
  add_test(NAME plugin_readmes_current
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plugin_readmes.py --check
                   --runner $<TARGET_FILE:yolotag-run> --root ${PROJECT_SOURCE_DIR})
  # One yolotag-run --describe per plugin, each loading (and probing) every plugin: minutes on a
  # loaded 2-core machine.
  set_tests_properties(plugin_readmes_current PROPERTIES ENVIRONMENT YOLOTAG_PLUGIN_PATH= TIMEOUT 300)
  # The plugin shape and "no plugin reaches into another's folder" (docs/architecture.md).
  add_test(NAME plugin_layout COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.py
                                      --root ${PROJECT_SOURCE_DIR})
endif()

# Further tools live in their own folders (cli/<tool>/CMakeLists.txt) and are picked up here.
file(GLOB tool_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT tool_lists)
foreach(list_file ${tool_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
