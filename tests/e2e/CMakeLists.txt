# End-to-end runs of the real binary.
add_test(NAME e2e.cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.render_default
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_default.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.cli_runs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_runs.sh $<TARGET_FILE:wrinkle> ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.bench_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_quick.sh $<TARGET_FILE:wrinkle>)
set_tests_properties(e2e.cli_bad_input e2e.cli_runs e2e.render_default e2e.bench_quick PROPERTIES
                     ENVIRONMENT "${WRINKLE_GPU_TEST_ENV};WRINKLE_TEST_PRELOAD=${WRINKLE_GPU_PRELOAD}")
