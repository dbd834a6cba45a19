# The `overlay` sink: the frames annotated with what the pipeline saw, as a video and/or a window.
yolotag_add_plugin(overlay sink
  CORE_SOURCES src/overlay_draw.cpp src/video_out.cpp src/display_check.cpp
  LIBRARIES opencv_imgproc opencv_videoio opencv_highgui
  TESTS tests/test_overlay_sink.cpp
  TEST_LIBRARIES opencv_imgproc opencv_videoio
  TEST_PLUGINS yolotag_source_sim yolotag_detector_apriltag yolotag_solver_pnp)

# The live window for real, on a virtual X server (Debian's xvfb; skipped without it): the
# default pipeline's first second with `display: true` runs to the end and exits 0.
if(YOLOTAG_BUILD_TESTS)
  add_test(NAME test_overlay_live_window_xvfb
           COMMAND bash -c "command -v xvfb-run >/dev/null || { echo 'xvfb-run not installed (Debian: xvfb)'; exit 77; }; \
exec xvfb-run -a \"$1\" \"$2\" --set source.duration_s=1 --set sinks.0.path=\"$3/live_poses.csv\" \
--set 'sinks.1={plugin: overlay, display: true}' --quiet"
                   live_window $<TARGET_FILE:yolotag-run> ${PROJECT_SOURCE_DIR}/pipelines/default.yaml
                   ${CMAKE_CURRENT_BINARY_DIR})
  # No session bus: Qt's highgui connects to one, and libdbus, finding no address, forks
  # dbus-launch from the already multithreaded process; under AddressSanitizer the child then
  # deadlocks in the allocator's lock (a hang) or jumps wild (a SEGV), 2 of 11 runs. With an
  # address that fails at once, 0 of 20.
  set_tests_properties(test_overlay_live_window_xvfb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                       ENVIRONMENT "DBUS_SESSION_BUS_ADDRESS=unix:path=/dev/null")
endif()
