find_package(GTest REQUIRED)
include(GoogleTest)

set(WRINKLE_ASSETS_DIR "${PROJECT_SOURCE_DIR}/../shared/assets" CACHE PATH "Third-party test assets")

add_executable(wrinkle-cpu-tests
  cpu/test_shader_compiler.cpp
  cpu/test_shapes.cpp
  cpu/test_height.cpp
  cpu/test_image_data.cpp
)
target_link_libraries(wrinkle-cpu-tests PRIVATE wrinkle::engine GTest::gtest_main)
target_compile_definitions(wrinkle-cpu-tests PRIVATE
  WRINKLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WRINKLE_ASSETS_DIR="${WRINKLE_ASSETS_DIR}")
gtest_discover_tests(wrinkle-cpu-tests TEST_PREFIX "cpu." DISCOVERY_TIMEOUT 60)

add_executable(wrinkle-gpu-tests
  gpu/gpu_test_main.cpp
  gpu/test_readback.cpp
  gpu/test_oracle.cpp
  gpu/test_normal_map.cpp
  gpu/test_requirements.cpp
)
target_link_libraries(wrinkle-gpu-tests PRIVATE wrinkle::engine GTest::gtest)
target_compile_definitions(wrinkle-gpu-tests PRIVATE
  WRINKLE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WRINKLE_ASSETS_DIR="${WRINKLE_ASSETS_DIR}")
# One process (one instance and device) for all GPU tests: lavapipe start-up is not free.
add_test(NAME gpu.all COMMAND wrinkle-gpu-tests)
set_tests_properties(gpu.all PROPERTIES ENVIRONMENT "LP_NUM_THREADS=2")

add_subdirectory(e2e)
