#include "scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace wrinkle {

Result<BumpMethod> parseBumpMethod(std::string_view name) {
  if (name == "flat") return BumpMethod::Flat;
  if (name == "normal-map") return BumpMethod::NormalMap;
  if (name == "blinn-analytic") return BumpMethod::BlinnAnalytic;
  if (name == "blinn-height") return BumpMethod::BlinnHeight;
  if (name == "normal-map-cotangent") return BumpMethod::NormalMapCotangent;
  if (name == "surface-gradient") return BumpMethod::SurfaceGradient;
  if (name == "displaced") return BumpMethod::Displaced;
  if (name == "exact") return BumpMethod::Exact;
  return Error{"unknown bump method '" + std::string(name) +
               "' (choose flat, blinn-analytic, blinn-height, normal-map, normal-map-cotangent, "
               "surface-gradient, displaced, or exact)"};
}

const char* bumpMethodName(BumpMethod method) {
  switch (method) {
    case BumpMethod::Flat: return "flat";
    case BumpMethod::NormalMap: return "normal-map";
    case BumpMethod::BlinnAnalytic: return "blinn-analytic";
    case BumpMethod::BlinnHeight: return "blinn-height";
    case BumpMethod::NormalMapCotangent: return "normal-map-cotangent";
    case BumpMethod::SurfaceGradient: return "surface-gradient";
    case BumpMethod::Displaced: return "displaced";
    case BumpMethod::Exact: return "exact";
  }
  return "?";
}

Result<HeightFilter> parseHeightFilter(std::string_view name) {
  if (name == "forward") return HeightFilter::Forward;
  if (name == "central") return HeightFilter::Central;
  if (name == "sobel") return HeightFilter::Sobel;
  if (name == "gather") return HeightFilter::Gather;
  return Error{"unknown height filter '" + std::string(name) + "' (choose forward, central, sobel or gather)"};
}

const char* heightFilterName(HeightFilter filter) {
  switch (filter) {
    case HeightFilter::Forward: return "forward";
    case HeightFilter::Central: return "central";
    case HeightFilter::Sobel: return "sobel";
    case HeightFilter::Gather: return "gather";
  }
  return "?";
}

Result<TextureSampling> parseTextureSampling(std::string_view name) {
  if (name == "trilinear") return TextureSampling::Trilinear;
  if (name == "level0") return TextureSampling::Level0;
  if (name == "nearest") return TextureSampling::Nearest;
  return Error{"unknown texture sampling '" + std::string(name) + "' (choose trilinear, level0 or nearest)"};
}

const char* textureSamplingName(TextureSampling sampling) {
  switch (sampling) {
    case TextureSampling::Trilinear: return "trilinear";
    case TextureSampling::Level0: return "level0";
    case TextureSampling::Nearest: return "nearest";
  }
  return "?";
}

Result<ShadingPrecision> parseShadingPrecision(std::string_view name) {
  if (name == "fp32") return ShadingPrecision::Fp32;
  if (name == "fp16") return ShadingPrecision::Fp16;
  return Error{"unknown precision '" + std::string(name) + "' (choose fp32 or fp16)"};
}

const char* shadingPrecisionName(ShadingPrecision precision) {
  return precision == ShadingPrecision::Fp16 ? "fp16" : "fp32";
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
  r.method = material.method;
  if (material.method == BumpMethod::BlinnAnalytic || material.method == BumpMethod::Exact) {
    r.uvs = true;
    r.analyticSurface = true;
  }
  if (material.method == BumpMethod::BlinnHeight) {
    r.uvs = true;
    r.analyticSurface = true;
    r.heightMap = true;
  }
  if (material.method == BumpMethod::SurfaceGradient) {
    r.uvs = true;
    r.heightMap = true;
  }
  if (material.method == BumpMethod::NormalMap) {
    r.uvs = true;
    r.tangents = true;
    r.normalMap = true;
  }
  if (material.method == BumpMethod::NormalMapCotangent) {
    r.uvs = true;
    r.normalMap = true;
  }
  if (material.baseColorTexture) {
    r.uvs = true;
    r.baseColorTexture = true;
  }
  r.doubleSided = material.doubleSided;
  if (material.tessellationLevel > 0) {
    r.tessellated = true;
    r.uvs = true;
    r.analyticSurface = true;
  }
  r.normalMapTwoChannel = r.normalMap && material.normalMapFormat == VK_FORMAT_R8G8_UNORM;
  if (r.normalMap || r.heightMap) r.bumpSampling = material.bumpSampling;
  r.fp16 = material.precision == ShadingPrecision::Fp16;
  return r;
}

}  // namespace wrinkle
