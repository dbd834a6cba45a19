# The shared tier first (plugins/shared/<name>/: libraries plugins link, never plugins
# themselves), then every plugin folder plugins/<kind>/<name>/ with a CMakeLists.txt; adding
# a plugin needs no edit here.
add_subdirectory(shared)
file(GLOB plugin_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
list(SORT plugin_lists)
foreach(list_file ${plugin_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  if(NOT dir MATCHES "^shared/")
    add_subdirectory(${dir})
  endif()
endforeach()
