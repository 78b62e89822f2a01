find_package(GTest REQUIRED)
include(GoogleTest)

# Environment of every test that creates a Vulkan device.
set(WRINKLE_GPU_TEST_ENV "LP_NUM_THREADS=2")
if(WRINKLE_SANITIZE)
  # lavapipe keeps a little global state (two 56-byte blocks) that the loader's dlclose at
  # vkDestroyInstance turns into an unreachable "leak" in an unknown module. Preloading the ICD keeps
  # it mapped, so LeakSanitizer still checks everything else. ASan's runtime must come first.
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE WRINKLE_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_file(WRINKLE_LVP_ICD libvulkan_lvp.so PATHS /usr/lib/x86_64-linux-gnu REQUIRED)
  set(WRINKLE_GPU_PRELOAD "${WRINKLE_LIBASAN}:${WRINKLE_LVP_ICD}")
endif()

# Third-party models and textures the tests render, kept in the repository unchanged (assets/CREDITS.md).
# Not a cache variable: an old cache must not keep pointing the tests somewhere else.
set(WRINKLE_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
# The assets are byte for byte the published files: a changed or missing file fails here.
add_test(NAME assets.sha256 COMMAND sha256sum --quiet -c SHA256SUMS WORKING_DIRECTORY ${WRINKLE_ASSETS_DIR})

# Tests mirror the engine's folders (gpu/, scene/, geometry/, gltf/, image/, render/); support/
# holds what they share. Two executables: the CPU tests (no Vulkan device; one ctest entry per
# test) and the GPU tests (one process, one lavapipe device for all of them).
add_executable(wrinkle-cpu-tests
  gpu/test_shader_compiler.cpp
  gpu/test_spirv_disk_cache.cpp
  gpu/test_mip_chain.cpp
  gpu/test_mip_chain_identity.cpp
  gpu/mip_chain_reference.cpp
  scene/test_shapes.cpp
  scene/test_height.cpp
  image/test_image_data.cpp
  image/test_jpeg_io.cpp
  image/test_image_compare.cpp
  gltf/test_gltf_import.cpp
  gltf/test_gltf_extensions.cpp
  gltf/test_gltf_images.cpp
  geometry/test_tangents.cpp
  geometry/test_bake.cpp
  scene/test_scene.cpp
  core/test_temporaries.cpp
  core/test_heap.cpp
  core/test_workers.cpp
)
# gpu/mip_chain_reference.cpp, a frozen copy of engine code, includes the engine's private headers.
target_include_directories(wrinkle-cpu-tests PRIVATE support ${PROJECT_SOURCE_DIR}/engine/private)
target_link_libraries(wrinkle-cpu-tests PRIVATE wrinkle::engine PNG::PNG JPEG::JPEG GTest::gtest_main)
target_compile_definitions(wrinkle-cpu-tests PRIVATE
  WRINKLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WRINKLE_ORACLE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/oracle"
  WRINKLE_VALIDATOR_DIR="${CMAKE_CURRENT_SOURCE_DIR}/validator"
  WRINKLE_GLTFPACK_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gltfpack"
  WRINKLE_FUZZ_REGRESSIONS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions"
  WRINKLE_ASSETS_DIR="${WRINKLE_ASSETS_DIR}")
# A library whose relocation waits for the test (core/test_workers.cpp): a dlopen in progress.
add_library(wrinkle-test-slow-relocation MODULE support/slow_relocation.cpp)
add_dependencies(wrinkle-cpu-tests wrinkle-test-slow-relocation)
target_compile_definitions(wrinkle-cpu-tests PRIVATE
  WRINKLE_TEST_SLOW_RELOCATION_LIBRARY="$<TARGET_FILE:wrinkle-test-slow-relocation>")
target_link_libraries(wrinkle-cpu-tests PRIVATE ${CMAKE_DL_LIBS})
gtest_discover_tests(wrinkle-cpu-tests TEST_PREFIX "cpu." DISCOVERY_TIMEOUT 60)

add_executable(wrinkle-gpu-tests
  support/gpu_test_main.cpp
  gpu/test_readback.cpp
  gpu/test_ownership.cpp
  gpu/test_context.cpp
  gpu/test_sync_validation.cpp
  gpu/test_texture_upload.cpp
  render/test_oracle.cpp
  render/test_normal_map.cpp
  render/test_requirements.cpp
  gltf/test_gltf_frames.cpp
  gltf/test_texture_transform.cpp
  gltf/test_gltfpack_renders.cpp
  render/test_bump_methods.cpp
  render/test_debug_views.cpp
  render/test_shader_height.cpp
  render/test_render_cache.cpp
  render/test_render_passes.cpp
)
target_include_directories(wrinkle-gpu-tests PRIVATE support)
target_link_libraries(wrinkle-gpu-tests PRIVATE wrinkle::engine GTest::gtest)
target_compile_definitions(wrinkle-gpu-tests PRIVATE
  WRINKLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WRINKLE_GLTFPACK_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gltfpack"
  WRINKLE_ASSETS_DIR="${WRINKLE_ASSETS_DIR}")
# One process (one instance and device) for all GPU tests: lavapipe start-up is not free.
add_test(NAME gpu.all COMMAND wrinkle-gpu-tests)
set_tests_properties(gpu.all PROPERTIES ENVIRONMENT "${WRINKLE_GPU_TEST_ENV};LD_PRELOAD=${WRINKLE_GPU_PRELOAD}")
if(WRINKLE_SANITIZE)
  # Under ASan + validation on a CPU rasterizer the GPU suite takes ~25 min (2 cores): past ctest's
  # default 1500 s.
  set_tests_properties(gpu.all PROPERTIES TIMEOUT 3600)
endif()

# The extremes suite (docs/extremes.md): every method through singular and extreme transforms,
# degenerate inputs and precision limits, the float AOV checked for NaN and Inf; and determinism
# over runs and lavapipe thread counts. Its own process, so that its cost shows on its own line.
add_executable(wrinkle-extremes-tests
  support/gpu_test_main.cpp
  render/test_extremes_transforms.cpp
  render/test_extremes_numerics.cpp
  render/test_extremes_inputs.cpp
  render/test_determinism.cpp
)
target_include_directories(wrinkle-extremes-tests PRIVATE support)
target_link_libraries(wrinkle-extremes-tests PRIVATE wrinkle::engine GTest::gtest)
target_compile_definitions(wrinkle-extremes-tests PRIVATE WRINKLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
add_test(NAME extremes.all COMMAND wrinkle-extremes-tests)
set_tests_properties(extremes.all PROPERTIES LABELS "extremes;gpu"
                     ENVIRONMENT "${WRINKLE_GPU_TEST_ENV};LD_PRELOAD=${WRINKLE_GPU_PRELOAD}")
if(WRINKLE_SANITIZE)
  set_tests_properties(extremes.all PROPERTIES TIMEOUT 3600)
endif()

add_subdirectory(e2e)

# The engine as another project uses it: cmake --install into a temporary prefix, tests/consumer
# built against that prefix with find_package(wrinkle), run, compared with the installed CLI.
# Not in the sanitizer build: the consumer would need the same instrumentation flags.
if(NOT WRINKLE_SANITIZE)
  add_test(NAME consumer.install_build_run
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(consumer.install_build_run PROPERTIES ENVIRONMENT "${WRINKLE_GPU_TEST_ENV}")
endif()
add_subdirectory(window)
