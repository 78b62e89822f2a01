#include "scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace wrinkle {

Result<BumpMethod> parseBumpMethod(std::string_view name) {
  if (name == "flat") return BumpMethod::Flat;
  if (name == "normal-map") return BumpMethod::NormalMap;
  return Error{"unknown bump method '" + std::string(name) + "' (choose flat or normal-map)"};
}

const char* bumpMethodName(BumpMethod method) {
  switch (method) {
    case BumpMethod::Flat: return "flat";
    case BumpMethod::NormalMap: return "normal-map";
  }
  return "?";
}

Camera perspectiveCamera(glm::vec3 eye, glm::vec3 target, float fovYDegrees, float aspect,
                         float zNear, float zFar, glm::vec3 up) {
  // GLM_FORCE_DEPTH_ZERO_TO_ONE gives Vulkan's depth range; +Y stays up because the viewport
  // has a negative height (offscreen.cpp).
  return {glm::lookAt(eye, target, up), glm::perspective(glm::radians(fovYDegrees), aspect, zNear, zFar)};
}

Camera orthographicCamera(glm::vec3 eye, glm::vec3 target, float halfHeight, float aspect,
                          float zNear, float zFar, glm::vec3 up) {
  const float halfWidth = halfHeight * aspect;
  return {glm::lookAt(eye, target, up),
          glm::ortho(-halfWidth, halfWidth, -halfHeight, halfHeight, zNear, zFar)};
}

DrawRequirements requirementsOf(const Material& material) {
  DrawRequirements r;
  if (material.method == BumpMethod::NormalMap) {
    r.uvs = true;
    r.tangents = true;
    r.normalMap = true;
  }
  if (material.baseColorTexture) {
    r.uvs = true;
    r.baseColorTexture = true;
  }
  r.doubleSided = material.doubleSided;
  return r;
}

}  // namespace wrinkle
