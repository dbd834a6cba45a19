# Every plugin folder plugins/<kind>/<name>/ with a CMakeLists.txt is built; adding a plugin
# needs no edit here.
file(GLOB plugin_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT plugin_lists)
foreach(list_file ${plugin_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
