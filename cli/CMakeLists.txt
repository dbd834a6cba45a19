# The tools link only the runtime library: every plugin is loaded with dlopen at run time.
add_executable(yolotag-run yolotag_run.cpp)
target_link_libraries(yolotag-run PRIVATE yolotag)
target_compile_options(yolotag-run PRIVATE -Wall -Wextra)
install(TARGETS yolotag-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Further tools live in their own folders (cli/<tool>/CMakeLists.txt) and are picked up here.
file(GLOB tool_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT tool_lists)
foreach(list_file ${tool_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
