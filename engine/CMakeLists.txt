# One folder per layer; a layer includes only those listed before it:
#   core (errors, enum names) -> image (pixels, file I/O) -> gpu (Vulkan objects, shader compiler)
#   -> scene (shapes, heights, materials) -> geometry (tangents, bake) -> gltf (read, import, export)
#   -> render (the forward pass and its variants) -> cli (what the front ends share: their options,
#   exit codes and messages; a library of its own, wrinkle::cli, as it needs CLI11)
add_library(wrinkle_engine STATIC
  core/heap.cpp
  core/install_dirs.cpp
  core/memory_budget.cpp
  core/temporaries.cpp
  core/workers.cpp
  image/image_data.cpp
  image/image_compare.cpp
  image/image_header.cpp
  image/jpeg_io.cpp
  image/png_io.cpp
  image/png_write.cpp
  image/normal_map.cpp
  image/normal_error.cpp
  gpu/buffer.cpp
  gpu/context.cpp
  gpu/descriptors.cpp
  gpu/huge_page_memory.cpp
  gpu/live_objects.cpp
  gpu/mip_chain.cpp
  gpu/offscreen.cpp
  gpu/pipeline.cpp
  gpu/shader_compiler.cpp
  gpu/spirv_disk_cache.cpp
  gpu/texture.cpp
  gpu/vk_check.cpp
  scene/height.cpp
  scene/normal_map_file.cpp
  scene/procedural_scene.cpp
  scene/scene.cpp
  scene/shapes.cpp
  geometry/bake.cpp
  geometry/tangents.cpp
  gltf/export.cpp
  gltf/extensions.cpp
  gltf/import.cpp
  gltf/meshopt.cpp
  gltf/primitive.cpp
  gltf/source.cpp
  gltf/summary.cpp
  render/angle_stats.cpp
  render/render_cache.cpp
  render/renderer.cpp
  render/height_bake.cpp
)
add_library(wrinkle::engine ALIAS wrinkle_engine)
set_target_properties(wrinkle_engine PROPERTIES EXPORT_NAME engine)
# Public: the headers beside the sources (installed to include/wrinkle) and wrinkle_shared.h.
# Private: private/, the headers no user of the engine includes (the glTF reader's and the tangent
# generator's internals, huge pages, the OpenImageIO module's interface); never installed.
target_include_directories(wrinkle_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
         $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaders/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/wrinkle>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/private)
target_compile_definitions(wrinkle_engine
  PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
# The installed layout, relative to the prefix (the prefix itself is found at run time).
set_source_files_properties(core/install_dirs.cpp PROPERTIES COMPILE_DEFINITIONS
  "WRINKLE_INSTALL_DATADIR=\"${CMAKE_INSTALL_DATADIR}\";WRINKLE_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\"")
# The mip chain's loops divide by square roots of sums of squares: without errno to set (never,
# for those) and with no floating-point exception flags to keep (nothing reads them), the compiler
# vectorises them. Neither option changes a value (tests/gpu/test_mip_chain_identity.cpp).
set_source_files_properties(gpu/mip_chain.cpp PROPERTIES COMPILE_OPTIONS
  "-fno-math-errno;-fno-trapping-math")
# Only the compiler needs the source tree's shader folder; keeping the path out of the other files'
# flags lets a compiler cache share their objects between checkouts.
set_source_files_properties(gpu/shader_compiler.cpp PROPERTIES
  COMPILE_DEFINITIONS "WRINKLE_SOURCE_SHADER_DIR=\"${PROJECT_SOURCE_DIR}/shaders\"")
target_link_libraries(wrinkle_engine
  PUBLIC Vulkan::Vulkan glm::glm
  PRIVATE PNG::PNG JPEG::JPEG meshoptimizer::meshoptimizer glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits Threads::Threads ${CMAKE_DL_LIBS})

add_library(wrinkle_cli STATIC
  cli/command_line.cpp
  cli/front_end.cpp
  cli/inputs.cpp
  cli/outputs.cpp
  cli/scene_options.cpp
  cli/text_values.cpp
)
add_library(wrinkle::cli ALIAS wrinkle_cli)
target_link_libraries(wrinkle_cli PUBLIC wrinkle_engine CLI11::CLI11)
if(WRINKLE_VALIDATION_DEFAULT)
  target_compile_definitions(wrinkle_cli PRIVATE WRINKLE_VALIDATION_DEFAULT=1)
endif()

# OpenImageIO, loaded on first use (image/image_data.cpp, image/image_io_module.h): linked into the executables
# it would cost each of them ~0.4 s of start-up (the loader resolving the ~250 libraries OIIO
# pulls in), also `wrinkle --help`. Built as <build>/lib/libwrinkle-oiio.so, which image/image_data.cpp
# finds from /proc/self/exe (<build>/bin/../lib), else at the path it was built at, or where
# WRINKLE_OIIO_MODULE says.
add_library(wrinkle_oiio MODULE image/image_io_oiio.cpp)
set_target_properties(wrinkle_oiio PROPERTIES
  OUTPUT_NAME wrinkle-oiio
  PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(wrinkle_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/private)
target_link_libraries(wrinkle_oiio PRIVATE PkgConfig::OIIO)
if(NOT WRINKLE_FUZZ)  # clang's sanitizers leave their runtime to the executable that loads the module
  target_link_options(wrinkle_oiio PRIVATE -Wl,--no-undefined)
endif()
# Everything that links the engine can read images, so building it builds the module.
add_dependencies(wrinkle_engine wrinkle_oiio)
set_source_files_properties(image/image_data.cpp PROPERTIES
  COMPILE_DEFINITIONS "WRINKLE_OIIO_MODULE_BUILD_PATH=\"$<TARGET_FILE:wrinkle_oiio>\"")

# cmake --install: the library, its public headers, the shaders it compiles at run time, the
# OpenImageIO module it loads, and a CMake package (find_package(wrinkle CONFIG) -> wrinkle::engine).
install(TARGETS wrinkle_engine EXPORT wrinkleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS wrinkle_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wrinkle
        FILES_MATCHING PATTERN "*.h" PATTERN "private" EXCLUDE
        PATTERN "cli" EXCLUDE)  # the front ends' option helpers (wrinkle::cli), not the engine
install(FILES ${PROJECT_SOURCE_DIR}/shaders/include/wrinkle_shared.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/wrinkle)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wrinkle/shaders)

set(WRINKLE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/wrinkle)
install(EXPORT wrinkleTargets NAMESPACE wrinkle:: DESTINATION ${WRINKLE_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/wrinkleConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/wrinkleConfig.cmake INSTALL_DESTINATION ${WRINKLE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/wrinkleConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/wrinkleConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/wrinkleConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/wrinkle_package_prefix.cpp.in
        DESTINATION ${WRINKLE_CMAKE_DIR})
