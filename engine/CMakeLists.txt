add_library(wrinkle_engine STATIC
  buffer.cpp
  scene.cpp
  context.cpp
  descriptors.cpp
  gltf_export.cpp
  gltf_import.cpp
  gltf_primitive.cpp
  gltf_source.cpp
  height.cpp
  image_data.cpp
  offscreen.cpp
  pipeline.cpp
  procedural_scene.cpp
  renderer.cpp
  shader_compiler.cpp
  shapes.cpp
  tangents.cpp
  texture.cpp
  vk_check.cpp
)
add_library(wrinkle::engine ALIAS wrinkle_engine)
target_include_directories(wrinkle_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders/include)
target_compile_definitions(wrinkle_engine
  PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL
  PRIVATE WRINKLE_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
target_link_libraries(wrinkle_engine
  PUBLIC Vulkan::Vulkan glm::glm
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits PkgConfig::OIIO Threads::Threads)
