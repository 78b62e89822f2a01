cmake_minimum_required(VERSION 3.25)
project(wrinkle VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(WRINKLE_VALIDATION_DEFAULT "Enable the Vulkan validation layer by default in the CLI" OFF)
option(WRINKLE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WRINKLE_BUILD_TESTS "Build the tests" ON)
option(WRINKLE_BUILD_SAMPLES "Build the windowed samples (GLFW)" ON)
option(WRINKLE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
                    -Wno-missing-field-initializers)
if(WRINKLE_SANITIZE)
  # vptr checks need RTTI, which Debian's glslang is built without (link fails on its typeinfo).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()
if(WRINKLE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WRINKLE_FUZZ needs clang (libFuzzer): cmake --preset fuzz")
  endif()
  # Everything instrumented for coverage and checked; the fuzzer's main is linked into the
  # targets alone (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# Debian 12 traps (docs/platform.md, "Packages and CMake"): glslang's config needs Threads first;
# OpenImageIO's exported target names a missing OpenCV folder, so use pkg-config for it.
find_package(Threads REQUIRED)
find_package(Vulkan REQUIRED)
find_package(glslang CONFIG REQUIRED)
find_package(glm REQUIRED)
# PNG (every render, golden image and normal map) and JPEG (glTF textures) without OpenImageIO's
# start-up (engine/image/image_data.h).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(CLI11 CONFIG REQUIRED)
# EXT_meshopt_compression decoder (libmeshoptimizer-dev 0.18).
find_package(meshoptimizer CONFIG REQUIRED)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_subdirectory(engine)
add_subdirectory(tools)
if(WRINKLE_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(WRINKLE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WRINKLE_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
