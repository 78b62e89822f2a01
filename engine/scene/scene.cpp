#include "scene/scene.h"

#include "core/enum_names.h"

#include <glm/gtc/matrix_transform.hpp>

namespace wrinkle {

namespace {

constexpr std::pair<BumpMethod, const char*> kBumpMethods[] = {
    {BumpMethod::Flat, "flat"},
    {BumpMethod::BlinnAnalytic, "blinn-analytic"},
    {BumpMethod::BlinnHeight, "blinn-height"},
    {BumpMethod::NormalMap, "normal-map"},
    {BumpMethod::NormalMapCotangent, "normal-map-cotangent"},
    {BumpMethod::SurfaceGradient, "surface-gradient"},
    {BumpMethod::Displaced, "displaced"},
    {BumpMethod::Exact, "exact"}};
constexpr std::pair<HeightFilter, const char*> kHeightFilters[] = {{HeightFilter::Forward, "forward"},
                                                                   {HeightFilter::Central, "central"},
                                                                   {HeightFilter::Sobel, "sobel"},
                                                                   {HeightFilter::Gather, "gather"}};
constexpr std::pair<TextureSampling, const char*> kSamplings[] = {{TextureSampling::Trilinear, "trilinear"},
                                                                  {TextureSampling::Level0, "level0"},
                                                                  {TextureSampling::Nearest, "nearest"}};
constexpr std::pair<ShadingPrecision, const char*> kPrecisions[] = {{ShadingPrecision::Fp32, "fp32"},
                                                                    {ShadingPrecision::Fp16, "fp16"}};

}  // namespace

Result<BumpMethod> parseBumpMethod(std::string_view name) {
  return parseEnum<BumpMethod>(kBumpMethods, "bump method", name);
}
const char* bumpMethodName(BumpMethod method) { return enumName<BumpMethod>(kBumpMethods, method); }

Result<HeightFilter> parseHeightFilter(std::string_view name) {
  return parseEnum<HeightFilter>(kHeightFilters, "height filter", name);
}
const char* heightFilterName(HeightFilter filter) { return enumName<HeightFilter>(kHeightFilters, filter); }

Result<TextureSampling> parseTextureSampling(std::string_view name) {
  return parseEnum<TextureSampling>(kSamplings, "texture sampling", name);
}
const char* textureSamplingName(TextureSampling sampling) { return enumName<TextureSampling>(kSamplings, sampling); }

constexpr std::pair<DebugView, const char*> kDebugViews[] = {
    {DebugView::None, "none"},
    {DebugView::ShadingNormal, "shading-normal"},
    {DebugView::GeometricNormal, "geometric-normal"},
    {DebugView::Tangent, "tangent"},
    {DebugView::Bitangent, "bitangent"},
    {DebugView::Handedness, "handedness"},
    {DebugView::Uv, "uv"},
    {DebugView::NormalTexture, "normal-texture"},
    {DebugView::AngleError, "angle-error"}};

Result<DebugView> parseDebugView(std::string_view name) {
  return parseEnum<DebugView>(kDebugViews, "debug view", name);
}
const char* debugViewName(DebugView view) { return enumName<DebugView>(kDebugViews, view); }
std::vector<DebugView> allDebugViews() {
  std::vector<DebugView> out;
  for (const auto& [view, name] : kDebugViews) out.push_back(view);
  return out;
}

Result<ShadingPrecision> parseShadingPrecision(std::string_view name) {
  return parseEnum<ShadingPrecision>(kPrecisions, "precision", name);
}
const char* shadingPrecisionName(ShadingPrecision precision) {
  return enumName<ShadingPrecision>(kPrecisions, precision);
}

namespace {

// glm::lookAt with an up vector parallel to the view direction builds a singular (NaN) view and
// the picture is empty. Then the up is the limit of the nearby views instead: a camera looking
// straight down, reached from the default side (+Z), has -Z at the top of the image; looking
// straight up, +Z. For an up vector other than +Y the fallback is the axis least aligned with it.
glm::mat4 lookAtView(glm::vec3 eye, glm::vec3 target, glm::vec3 up) {
  const glm::vec3 forward = target - eye;
  const float scale = glm::length(forward) * glm::length(up);
  if (glm::length(glm::cross(forward, up)) <= 1e-6f * scale) {
    const glm::vec3 a = glm::abs(up);
    const glm::vec3 axis = a.z <= a.x && a.z <= a.y ? glm::vec3(0, 0, 1)
                           : a.x <= a.y             ? glm::vec3(1, 0, 0)
                                                    : glm::vec3(0, 1, 0);
    up = glm::dot(forward, up) < 0.0f ? -axis : axis;
  }
  return glm::lookAt(eye, target, up);
}

}  // namespace

Camera perspectiveCamera(glm::vec3 eye, glm::vec3 target, float fovYDegrees, float aspect,
                         float zNear, float zFar, glm::vec3 up) {
  // GLM_FORCE_DEPTH_ZERO_TO_ONE gives Vulkan's depth range; +Y stays up because the viewport
  // has a negative height (gpu/offscreen.cpp).
  return {lookAtView(eye, target, up),
          glm::perspective(glm::radians(fovYDegrees), aspect, zNear, zFar)};
}

Camera orthographicCamera(glm::vec3 eye, glm::vec3 target, float halfHeight, float aspect,
                          float zNear, float zFar, glm::vec3 up) {
  const float halfWidth = halfHeight * aspect;
  return {lookAtView(eye, target, up),
          glm::ortho(-halfWidth, halfWidth, -halfHeight, halfHeight, zNear, zFar)};
}

DrawRequirements requirementsOf(const Material& material) {
  DrawRequirements r;
  r.method = material.method;
  if (material.method == BumpMethod::BlinnAnalytic || material.method == BumpMethod::Exact) {
    r.uvs = true;
    r.analyticSurface = true;
  }
  // A height written as a shader function is read in place of a height texture.
  r.heightShader = material.height.function == HeightFunction::Shader;
  if (material.method == BumpMethod::BlinnHeight) {
    r.uvs = true;
    r.analyticSurface = true;
    r.heightMap = !r.heightShader;
  }
  if (material.method == BumpMethod::SurfaceGradient) {
    r.uvs = true;
    r.heightMap = !r.heightShader;
  }
  if (r.heightShader) r.uvs = true;  // the file's baseColor(uv) may be called in any variant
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
  const DebugView view = material.debugView;
  if (view == DebugView::Tangent || view == DebugView::Bitangent || view == DebugView::Handedness) {
    r.uvs = true;
    r.tangents = true;
  }
  if (view == DebugView::Uv) r.uvs = true;
  if (view == DebugView::AngleError) {
    r.uvs = true;
    r.analyticSurface = true;
  }
  r.doubleSided = material.doubleSided;
  if (material.tessellationLevel > 0) {
    r.tessellated = true;
    r.uvs = true;
    r.analyticSurface = true;
  }
  r.uvTransform = (r.normalMap && !material.normalUv.isIdentity()) ||
                  (r.baseColorTexture && !material.baseColorUv.isIdentity());
  r.normalMapTwoChannel = r.normalMap && material.normalMapFormat == VK_FORMAT_R8G8_UNORM;
  if (r.normalMap || r.heightMap) r.bumpSampling = material.bumpSampling;
  r.fp16 = material.precision == ShadingPrecision::Fp16;
  return r;
}

Status overrideMethod(Scene& scene, BumpMethod method, std::vector<std::string>& warnings) {
  const bool mapMethod =
      method == BumpMethod::NormalMap || method == BumpMethod::NormalMapCotangent;
  if (method != BumpMethod::Flat && !mapMethod && !scene.objects.empty()) {
    const bool analytic = method == BumpMethod::BlinnAnalytic || method == BumpMethod::Exact;
    return Error{"cannot apply to object '" +
                 scene.objects[0].name + "' (nor any material from a file): it needs " +
                 (analytic ? "the exact surface under the mesh" : "a height function") +
                 ", which only the procedural shapes have; for a file use flat, normal-map or "
                 "normal-map-cotangent"};
  }
  std::vector<std::string> flat;
  for (SceneObject& obj : scene.objects) {
    if (mapMethod && !obj.material.normalMap) {
      obj.material.method = BumpMethod::Flat;
      flat.push_back(obj.name);
    } else {
      obj.material.method = method;
    }
  }
  if (!flat.empty()) {
    std::string names;
    for (std::size_t i = 0; i < flat.size() && i < 3; ++i)
      names += (i ? ", '" : "'") + flat[i] + "'";
    if (flat.size() > 3) names += " and " + std::to_string(flat.size() - 3) + " more";
    warnings.push_back(std::string(bumpMethodName(method)) + ": " + std::to_string(flat.size()) +
                       " of " + std::to_string(scene.objects.size()) +
                       " objects have no normal map and are drawn flat (" + names + ")");
  }
  return {};
}

namespace {

bool isTrilinear(const Material& m) {
  const SamplerDesc& d = m.normalSampler;
  return d.magFilter == VK_FILTER_LINEAR && d.minFilter == VK_FILTER_LINEAR &&
         d.mipmapMode == VK_SAMPLER_MIPMAP_MODE_LINEAR && m.normalMipmaps;
}

const char* filterName(VkFilter f) { return f == VK_FILTER_NEAREST ? "nearest" : "linear"; }

}  // namespace

std::string describeBumpSampling(const Material& m) {
  if (m.bumpSampling != TextureSampling::Trilinear || isTrilinear(m)) return textureSamplingName(m.bumpSampling);
  const SamplerDesc& d = m.normalSampler;
  std::string mips = !m.normalMipmaps ? "no mips"
                     : d.mipmapMode == VK_SAMPLER_MIPMAP_MODE_NEAREST ? "nearest mip"
                                                                      : "linear between mips";
  return std::string("the file's sampler: mag ") + filterName(d.magFilter) + ", min " + filterName(d.minFilter) +
         ", " + mips;
}

void overrideBumpSampling(Scene& scene, TextureSampling sampling, std::vector<std::string>& notes) {
  for (SceneObject& obj : scene.objects) {
    Material& m = obj.material;
    m.bumpSampling = sampling;
    if (!m.normalMap || sampling != TextureSampling::Trilinear || isTrilinear(m)) continue;
    const std::string fileSampler = describeBumpSampling(m).substr(std::string("the file's sampler: ").size());
    notes.push_back("--sampling trilinear replaces the file's sampler of object '" + obj.name + "' (" + fileSampler +
                    ")");
    m.normalSampler.magFilter = m.normalSampler.minFilter = VK_FILTER_LINEAR;
    m.normalSampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    m.normalMipmaps = true;
  }
}

}  // namespace wrinkle
