# The windowed samples on a private Xvfb: each script starts its own server and ends everything
# it started. They need Xvfb, xdotool, xwd, xwdtopnm and OpenImageIO's Python module
# (tools/setup-debian12.sh installs them).
set(_window_env "LP_NUM_THREADS=2")
set(_here ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME window.no_display
         COMMAND bash ${_here}/no_display.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.viewer_matches_offscreen
         COMMAND bash ${_here}/viewer_matches_offscreen.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle>)
add_test(NAME window.viewer_command_line
         COMMAND bash ${_here}/viewer_command_line.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle>)
add_test(NAME window.viewer_debug_views
         COMMAND bash ${_here}/viewer_debug_views.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle>)
add_test(NAME window.viewer_split_view
         COMMAND bash ${_here}/viewer_split_view.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle>)
add_test(NAME window.viewer_resize
         COMMAND bash ${_here}/viewer_resize.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle>)
add_test(NAME window.viewer_outside_screenshot
         COMMAND bash ${_here}/viewer_outside_screenshot.sh $<TARGET_FILE:wrinkle-viewer>)
add_test(NAME window.viewer_present_paths
         COMMAND bash ${_here}/viewer_present_paths.sh $<TARGET_FILE:wrinkle-viewer>)
add_test(NAME window.playground_once
         COMMAND bash ${_here}/playground_once.sh $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.playground_error
         COMMAND bash ${_here}/playground_error.sh $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.playground_error_view
         COMMAND bash ${_here}/playground_error_view.sh $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.playground_watch
         COMMAND bash ${_here}/playground_watch.sh $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.playground_worker_restart
         COMMAND bash ${_here}/playground_worker_restart.sh $<TARGET_FILE:wrinkle-playground>)
add_test(NAME window.viewer_scripted_failures
         COMMAND bash ${_here}/viewer_scripted_failures.sh $<TARGET_FILE:wrinkle-viewer>)
add_test(NAME window.playground_messages
         COMMAND bash ${_here}/playground_messages.sh $<TARGET_FILE:wrinkle-playground>
                 $<TARGET_FILE:wrinkle>)
set_tests_properties(window.no_display window.viewer_matches_offscreen window.viewer_command_line
                     window.viewer_debug_views window.viewer_split_view
                     window.viewer_resize
                     window.viewer_outside_screenshot window.viewer_present_paths window.playground_once window.playground_error
                     window.playground_error_view window.playground_watch
                     window.playground_worker_restart
                     window.viewer_scripted_failures window.playground_messages
                     PROPERTIES ENVIRONMENT "${_window_env}" TIMEOUT 180 SKIP_RETURN_CODE 77)

# SIGINT and SIGTERM while the samples write an image: the temporary goes, the old file stays.
add_test(NAME window.samples_interrupted
         COMMAND bash ${_here}/samples_interrupted.sh $<TARGET_FILE:wrinkle-viewer>
                 $<TARGET_FILE:wrinkle-playground>)
set_tests_properties(window.samples_interrupted
                     PROPERTIES ENVIRONMENT "${_window_env}" TIMEOUT 300 SKIP_RETURN_CODE 77)

# The panels' layout, through Dear ImGui alone (no window, no display, no GPU): one ctest entry per
# test, named window.Panels.*.
add_executable(wrinkle-panel-tests test_panels.cpp
               ${PROJECT_SOURCE_DIR}/samples/viewer/ui.cpp
               ${PROJECT_SOURCE_DIR}/samples/playground/panel.cpp)
target_include_directories(wrinkle-panel-tests PRIVATE ${PROJECT_SOURCE_DIR}/samples/viewer
                                                       ${PROJECT_SOURCE_DIR}/samples/playground)
target_link_libraries(wrinkle-panel-tests PRIVATE wrinkle_window_common GTest::gtest_main)
# Ten viewers and ten renders: more than the others' three.
set_tests_properties(window.viewer_debug_views PROPERTIES TIMEOUT 600)

gtest_discover_tests(wrinkle-panel-tests TEST_PREFIX "window." DISCOVERY_TIMEOUT 60)

# The panel's cached layer against ImGui's own drawing, on lavapipe with validation on (one
# process, one device: window.panel_layer).
add_executable(wrinkle-panel-layer-tests test_panel_layer.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/gpu_test_main.cpp
               ${PROJECT_SOURCE_DIR}/samples/viewer/ui.cpp)
target_include_directories(wrinkle-panel-layer-tests PRIVATE ${PROJECT_SOURCE_DIR}/samples/viewer
                                                             ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(wrinkle-panel-layer-tests PRIVATE wrinkle_window_common GTest::gtest)
target_compile_definitions(wrinkle-panel-layer-tests PRIVATE
  WRINKLE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
add_test(NAME window.panel_layer COMMAND wrinkle-panel-layer-tests)
set_tests_properties(window.panel_layer PROPERTIES
                     ENVIRONMENT "${WRINKLE_GPU_TEST_ENV};LD_PRELOAD=${WRINKLE_GPU_PRELOAD}")

# The presenter's frames back to back under synchronization validation (between submissions too),
# on Xvfb (both paths; the panel layer redrawn in some frames and reused in others), then the
# viewer in the same mode: window.presenter_sync.
add_executable(wrinkle-presenter-sync-tests test_presenter_sync.cpp)
target_link_libraries(wrinkle-presenter-sync-tests PRIVATE wrinkle_window_common GTest::gtest)
add_test(NAME window.presenter_sync
         COMMAND bash ${_here}/presenter_sync.sh $<TARGET_FILE:wrinkle-presenter-sync-tests>
                 $<TARGET_FILE:wrinkle-viewer>)
set_tests_properties(window.presenter_sync PROPERTIES
                     ENVIRONMENT "${_window_env}" TIMEOUT 180 SKIP_RETURN_CODE 77)
