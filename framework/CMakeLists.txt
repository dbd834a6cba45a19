# libyolotag: the SDK (data types, parameters, camera model, landmark map) and the runtime
# (plugin loader, pipeline validation, runner, test kit) in one shared library, so plugins and
# tools link exactly one thing.
add_library(yolotag SHARED
  src/errors.cpp
  src/geometry.cpp
  src/telemetry.cpp
  src/commanded_acceleration.cpp
  src/params.cpp
  src/camera_model.cpp
  src/landmark_map.cpp
  src/marker_prediction.cpp
  src/stage.cpp
  src/stage_context.cpp
  src/yaml_util.cpp
  src/plugin_library.cpp
  src/plugin_probe.cpp
  src/plugin_registry.cpp
  src/output_file.cpp
  src/output_paths.cpp
  src/pose_rules.cpp
  src/pipeline_config.cpp
  src/pipeline_yaml.cpp
  src/run_stats.cpp
  src/stage_loop.cpp
  src/make_stage.cpp
  src/runner.cpp
  src/testkit.cpp
  src/testkit_run.cpp
)
add_library(yolotag::sdk ALIAS yolotag)
target_include_directories(yolotag PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(yolotag
  PUBLIC opencv_core opencv_imgproc opencv_calib3d Eigen3::Eigen Threads::Threads
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(yolotag PRIVATE
  YOLOTAG_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${YOLOTAG_PLUGIN_SUBDIR}"
  YOLOTAG_VERSION="${PROJECT_VERSION}")
target_compile_options(yolotag PRIVATE -Wall -Wextra)
set_target_properties(yolotag PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                         EXPORT_NAME sdk)

# ---- install: the SDK for out-of-tree plugins ----------------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS yolotag EXPORT yolotagTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/yolotag DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT yolotagTargets NAMESPACE yolotag:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/yolotag)
configure_package_config_file(cmake/yolotagConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/yolotagConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/yolotag)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/yolotagConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/yolotagConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/yolotagConfigVersion.cmake
              cmake/YolotagPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/yolotag)
