# End-to-end runs of the real binary.
# With the samples built, their command lines are tried too (before any window opens).
if(TARGET wrinkle-viewer AND TARGET wrinkle-playground)
  set(_samples $<TARGET_FILE:wrinkle-viewer> $<TARGET_FILE:wrinkle-playground>)
endif()
add_test(NAME e2e.cli_bad_input
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:wrinkle> ${_samples})
add_test(NAME e2e.interrupt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:wrinkle> ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.render_default
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_default.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.cli_runs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_runs.sh $<TARGET_FILE:wrinkle> ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.bench_quick
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_quick.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.bench_shard
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_shard.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.render_embedded_glb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_embedded_glb.sh $<TARGET_FILE:wrinkle>
                 ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.render_no_oiio
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_no_oiio.sh $<TARGET_FILE:wrinkle> ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.render_drivers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_drivers.sh $<TARGET_FILE:wrinkle>)
add_test(NAME e2e.info_gltf
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/info_gltf.sh $<TARGET_FILE:wrinkle> ${WRINKLE_ASSETS_DIR})
add_test(NAME e2e.golden_runner
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_runner.sh $<TARGET_FILE:wrinkle>)
# wrinkle's own goldens (tests/golden/manifest.json), through the runner users get; on failure
# build/tests/golden-out/report.html shows golden, actual and difference side by side.
add_test(NAME golden.suite
         COMMAND $<TARGET_FILE:wrinkle> golden ${PROJECT_SOURCE_DIR}/tests/golden/manifest.json --validation
                 --quiet --out-dir ${PROJECT_BINARY_DIR}/tests/golden-out
                 --junit ${PROJECT_BINARY_DIR}/tests/golden-junit.xml)
set_tests_properties(e2e.cli_bad_input e2e.interrupt e2e.cli_runs e2e.render_default e2e.bench_quick e2e.bench_shard
                     e2e.render_embedded_glb
                     e2e.info_gltf e2e.render_no_oiio e2e.render_drivers e2e.golden_runner golden.suite PROPERTIES
                     ENVIRONMENT "${WRINKLE_GPU_TEST_ENV};WRINKLE_TEST_PRELOAD=${WRINKLE_GPU_PRELOAD}")
