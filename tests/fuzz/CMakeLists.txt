# libFuzzer targets (issue 13): configured by the `fuzz` preset (clang, -DWRINKLE_FUZZ=ON), never
# by the default build. tests/fuzz/run.sh runs each for a budget; ctest runs each for 10 s.
set(_src ${PROJECT_SOURCE_DIR})
function(wrinkle_fuzz_target name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE wrinkle::cli)
endfunction()

wrinkle_fuzz_target(fuzz_gltf fuzz_gltf.cpp)
wrinkle_fuzz_target(fuzz_image fuzz_image.cpp)
wrinkle_fuzz_target(fuzz_golden_manifest fuzz_golden_manifest.cpp ${_src}/tools/wrinkle/golden_manifest.cpp)
target_include_directories(fuzz_golden_manifest PRIVATE ${_src}/tools/wrinkle)
wrinkle_fuzz_target(fuzz_playground fuzz_playground.cpp ${_src}/samples/playground/shader_builder.cpp
                    ${_src}/samples/playground/ladder.cpp ${_src}/samples/common/options.cpp)
target_include_directories(fuzz_playground PRIVATE ${_src}/samples/playground ${_src}/samples/common)

set(WRINKLE_FUZZ_TARGETS fuzz_gltf fuzz_image fuzz_golden_manifest fuzz_playground)
add_custom_target(fuzz_all DEPENDS ${WRINKLE_FUZZ_TARGETS})
# Each target for a short budget from its seed corpus: keeps them building and running in CI. The
# mutations come from a fixed seed, so a failure in CI replays on any machine (run.sh --seed 1);
# run.sh alone draws a new seed each run, to look further.
foreach(target ${WRINKLE_FUZZ_TARGETS})
  add_test(NAME fuzz.${target}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh --seconds 10 --seed 1 --build ${PROJECT_BINARY_DIR} ${target})
  set_tests_properties(fuzz.${target} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()
