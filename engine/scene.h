// What to render: objects (mesh + material + transform), one light, a camera. Plain values; the
// renderer derives from them what each draw needs and builds nothing else.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "error.h"
#include "image_data.h"
#include "mesh_data.h"
#include "texture.h"

namespace wrinkle {

/// How the shading normal is made (the ladder of DESIGN.md; more arrive with the bump-method issue).
enum class BumpMethod {
  Flat,       // the interpolated vertex normal
  NormalMap,  // tangent-space normal map decoded in the vertex tangent frame
};

Result<BumpMethod> parseBumpMethod(std::string_view name);
const char* bumpMethodName(BumpMethod method);

struct Material {
  BumpMethod method = BumpMethod::Flat;
  glm::vec3 baseColor{0.8f, 0.8f, 0.8f};  // linear
  float ka = 0.1f;
  float kd = 0.8f;
  float ks = 0.4f;
  float shininess = 32.0f;
  bool blinnPhong = false;
  // Base colour texture (glTF baseColorTexture, sRGB), multiplied with baseColor; none: white.
  std::shared_ptr<const ImageData> baseColorTexture;
  SamplerDesc baseColorSampler;
  // glTF doubleSided: back faces are drawn, with the whole frame flipped so a back face is lit
  // as seen from its own side. Single-sided materials cull back faces.
  bool doubleSided = false;
  // Normal map (BumpMethod::NormalMap only).
  std::shared_ptr<const ImageData> normalMap;
  VkFormat normalMapFormat = VK_FORMAT_R8G8B8A8_UNORM;
  float normalScale = 1.0f;  // glTF normalTexture.scale
  SamplerDesc normalSampler;
  bool normalMipmaps = true;
};

struct Light {
  glm::vec3 position{3.0f, 4.0f, 5.0f};  // world space: a point light, or the direction towards
  bool directional = false;              // the light when directional
  glm::vec3 color{1.0f, 1.0f, 1.0f};     // Il
  glm::vec3 ambient{1.0f, 1.0f, 1.0f};   // Ia
};

struct Camera {
  glm::mat4 view{1.0f};        // eye from world: camera at the origin looking down -Z, +Y up
  glm::mat4 projection{1.0f};  // clip from eye, Vulkan depth range [0, 1], +Y up
};

/// A perspective camera at `eye` looking at `target`; fovY in degrees.
Camera perspectiveCamera(glm::vec3 eye, glm::vec3 target, float fovYDegrees, float aspect,
                         float zNear = 0.05f, float zFar = 100.0f, glm::vec3 up = {0, 1, 0});
/// An orthographic camera showing `halfHeight` above and below the view axis.
Camera orthographicCamera(glm::vec3 eye, glm::vec3 target, float halfHeight, float aspect,
                          float zNear = 0.05f, float zFar = 100.0f, glm::vec3 up = {0, 1, 0});

struct SceneObject {
  std::string name;
  MeshData mesh;
  glm::mat4 model{1.0f};
  Material material;
};

struct Scene {
  std::vector<SceneObject> objects;
  Light light;
  Camera camera;
  glm::vec4 background{0.02f, 0.02f, 0.03f, 1.0f};  // linear
};

/// What one draw needs, derived from its material: the engine builds exactly this.
struct DrawRequirements {
  bool uvs = false;
  bool tangents = false;
  bool normalMap = false;
  bool baseColorTexture = false;
  bool doubleSided = false;
};

DrawRequirements requirementsOf(const Material& material);

}  // namespace wrinkle
