# The tools link only the runtime library: every plugin is loaded with dlopen at run time.
add_executable(yolotag-run yolotag_run.cpp)
target_link_libraries(yolotag-run PRIVATE yolotag)
target_compile_options(yolotag-run PRIVATE -Wall -Wextra)
install(TARGETS yolotag-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
