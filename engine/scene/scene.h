// What to render: objects (mesh + material + transform), one light, a camera. Plain values; the
// renderer derives from them what each draw needs and builds nothing else.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "core/error.h"
#include "scene/height.h"
#include "image/image_data.h"
#include "scene/mesh_data.h"
#include "scene/uv_transform.h"
#include "gpu/texture.h"

namespace wrinkle {

/// How the shading normal is made (the ladder of docs/methods.md).
enum class BumpMethod {
  Flat,           // the interpolated vertex normal
  NormalMap,      // tangent-space normal map decoded in the vertex tangent frame
  BlinnAnalytic,  // Blinn 1978, N~ = N + D, with phi and its exact derivatives in GLSL
  BlinnHeight,    // the same N + D, phi from a height texture, derivatives by finite differences
  NormalMapCotangent,  // normal map in a per-pixel frame from screen-space derivatives (no tangents)
  SurfaceGradient,     // height-map bump from screen-space derivatives (Mikkelsen 2010), no tangents
  Displaced,      // the real thing: a dense mesh moved by phi n, with exact vertex normals
  Exact,          // not a bump method: the exact normal of f + phi n, the ground truth
};

/// Finite differences of blinn-height, on the texel grid: forward (3 taps), central (4), Sobel (9),
/// or gather: the exact derivative of the bilinear interpolant from one textureGather (4 texels).
/// The values are the numbers the shaders read (shaders/include/wrinkle_shared.h).
enum class HeightFilter {
  Forward = WRINKLE_HEIGHT_FILTER_FORWARD,
  Central = WRINKLE_HEIGHT_FILTER_CENTRAL,
  Sobel = WRINKLE_HEIGHT_FILTER_SOBEL,
  Gather = WRINKLE_HEIGHT_FILTER_GATHER,
};
Result<HeightFilter> parseHeightFilter(std::string_view name);
const char* heightFilterName(HeightFilter filter);

/// The exact parametric surface under a procedural mesh (shapes.h), for the methods that need its
/// derivatives at the pixel's (u, v). None for meshes from files.
struct AnalyticSurface {
  // The values are the numbers the shaders read (shaders/include/wrinkle_shared.h).
  enum Kind {
    None = WRINKLE_SHAPE_NONE,
    Plane = WRINKLE_SHAPE_PLANE,
    Sphere = WRINKLE_SHAPE_SPHERE,
    Torus = WRINKLE_SHAPE_TORUS,
    Cone = WRINKLE_SHAPE_CONE,
  } kind = None;
  glm::vec2 params{0.0f};  // plane: width, height; sphere: radius; torus: major, minor radius;
                           // cone: radius, height
};

/// How the bump texture (normal map or height map) is sampled: the cost side of the study.
///   Trilinear: texture() with implicit LOD, mips, linear filtering (the default; correct at any
///     scale).
///   Level0: textureLod(..., 0.0), bilinear on the top level only. The same result as Trilinear
///     wherever the map is magnified (LOD < 0), without the per-pixel LOD; aliases where minified.
///   Nearest: level 0, nearest texel (no filtering at all).
enum class TextureSampling { Trilinear, Level0, Nearest };
Result<TextureSampling> parseTextureSampling(std::string_view name);
const char* textureSamplingName(TextureSampling sampling);

/// The arithmetic precision of the shading stage: the normal's construction from its inputs
/// (decode, frame, Blinn's N + D, the derivative frames) and Phong. Fp16 uses float16_t
/// (shaderFloat16); the inputs (interpolated varyings, texels, the analytic height and surface,
/// whose phase arguments reach 100 radians) stay fp32.
enum class ShadingPrecision { Fp32, Fp16 };
Result<ShadingPrecision> parseShadingPrecision(std::string_view name);
const char* shadingPrecisionName(ShadingPrecision precision);

Result<BumpMethod> parseBumpMethod(std::string_view name);
const char* bumpMethodName(BumpMethod method);

/// What the fragment stage writes instead of the lit colour (as glTF-Sample-Viewer's debug
/// channels). Vectors are eye space, shown as v * 0.5 + 0.5; the colour holds the shown value as
/// its sRGB code (value * 255, not sRGB-encoded), and the normal AOV, when on, the raw value:
///   ShadingNormal: the method's normal N (the normal AOV without a debug view).
///   GeometricNormal: the interpolated vertex normal, before any bump.
///   Tangent, Bitangent: T and B = w cross(N, T) of the vertex frame the normal map is decoded in
///     (needs tangents); Handedness: w, green +1, red -1 (AOV: w, 0, 0).
///   Uv: (u, v, 0), the mesh's UV set.
///   NormalTexture: the normal map's texel as sampled, raw (needs a method that reads one).
///   AngleError: the angle between N and the exact normal of f + phi n at the pixel's (u, v) (the
///     exact method's normal) as a heat map (WRINKLE_HEAT_STOP*) from 0 to debugScaleDeg; the AOV
///     holds (degrees, 0, 0). Needs the exact surface: a procedural shape.
enum class DebugView {
  None = 0,
  ShadingNormal = WRINKLE_DEBUG_SHADING_NORMAL,
  GeometricNormal = WRINKLE_DEBUG_GEOMETRIC_NORMAL,
  Tangent = WRINKLE_DEBUG_TANGENT,
  Bitangent = WRINKLE_DEBUG_BITANGENT,
  Handedness = WRINKLE_DEBUG_HANDEDNESS,
  Uv = WRINKLE_DEBUG_UV,
  NormalTexture = WRINKLE_DEBUG_NORMAL_TEXTURE,
  AngleError = WRINKLE_DEBUG_ANGLE_ERROR,
};
Result<DebugView> parseDebugView(std::string_view name);
const char* debugViewName(DebugView view);
/// Every debug view, None first, in the order above (what the viewer's panel lists).
std::vector<DebugView> allDebugViews();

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
  UvTransform baseColorUv;  // where the base colour texture lies on the UV set
  // glTF doubleSided: back faces are drawn, with the whole frame flipped so a back face is lit
  // as seen from its own side. Single-sided materials cull back faces.
  bool doubleSided = false;
  // The analytic height and surface (BlinnAnalytic, BlinnHeight's f_u and f_v, and Exact).
  HeightDesc height;
  AnalyticSurface surface;
  // Height texture (BlinnHeight, SurfaceGradient): one channel, phi = heightOffset + heightScale * t.
  std::shared_ptr<const ImageData> heightMap;
  float heightScale = 1.0f;
  float heightOffset = 0.0f;
  HeightFilter heightFilter = HeightFilter::Central;
  // GPU displacement (tessellation shaders, shaders/displace.*): when above 0, each triangle of the
  // mesh is split this many times per edge and every generated vertex moved to f + phi n with the
  // exact normal, from the analytic surface and height. The mesh then only carries (u, v).
  int tessellationLevel = 0;
  // The bump texture's sampling (normal map or height map) and the shading precision.
  TextureSampling bumpSampling = TextureSampling::Trilinear;
  ShadingPrecision precision = ShadingPrecision::Fp32;
  // Normal map (the normal-map methods). VK_FORMAT_R8G8_UNORM holds x, y only: z is rebuilt as
  // sqrt(1 - x^2 - y^2) in the shader.
  std::shared_ptr<const ImageData> normalMap;
  VkFormat normalMapFormat = VK_FORMAT_R8G8B8A8_UNORM;
  float normalScale = 1.0f;  // glTF normalTexture.scale
  SamplerDesc normalSampler;
  bool normalMipmaps = true;
  // Where the normal map lies on the UV set; its tangent frame turns and mirrors with it
  // (UvTransform::normalFrame).
  UvTransform normalUv;
  // Test switch: the wrong sign for Vulkan's screen-space Y in the derivative-based methods (a
  // test shows it fails).
  bool debugFlipScreenY = false;
  // Test switch: blinn-height's central differences as four taps of the height texture in the
  // shader, as before they were taken at upload (a test compares the two; float height maps always
  // take the four taps).
  bool debugHeightTaps = false;
  // What the fragment stage shows (DebugView); the angle-error view's full scale in degrees.
  DebugView debugView = DebugView::None;
  float debugScaleDeg = 10.0f;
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

/// A perspective camera at `eye` looking at `target`; fovY in degrees. Every direction renders:
/// with `up` parallel to the view (the default +Y, looking straight down or up) the image's top is
/// -Z looking down and +Z looking up, the limit of the views next to it.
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
  std::vector<std::string> warnings;  // what building it noticed, for the front end to print
};

/// What one draw needs, derived from its material: the engine builds exactly this.
struct DrawRequirements {
  bool uvs = false;
  bool tangents = false;
  bool normalMap = false;
  bool baseColorTexture = false;
  bool doubleSided = false;
  bool analyticSurface = false;  // the shader evaluates the surface (and maybe the height) at uv
  bool heightMap = false;
  // The height is a GLSL function in a file (HeightFunction::Shader): every variant of the draw
  // includes it (WRINKLE_USER_HEIGHT), blinn-height and surface-gradient need no height map.
  bool heightShader = false;
  bool normalMapTwoChannel = false;  // RG normal map: z rebuilt
  bool tessellated = false;          // Material::tessellationLevel > 0
  bool uvTransform = false;  // a sampled texture lies on its UV set by a non-identity UvTransform
  TextureSampling bumpSampling = TextureSampling::Trilinear;  // only with a bump texture
  bool fp16 = false;
  BumpMethod method = BumpMethod::Flat;
};

DrawRequirements requirementsOf(const Material& material);

/// An explicit bump method for a scene read from a file, whose materials chose their own: the one
/// rule every front end applies. flat applies to every material; normal-map and
/// normal-map-cotangent to those with a normal map, and the others are drawn flat with a warning
/// naming them. The methods that need what no file material has (the exact surface under the
/// mesh: blinn-analytic, exact; a height: blinn-height, surface-gradient, displaced) are an Error
/// naming the material; the scene is then unchanged.
Status overrideMethod(Scene& scene, BumpMethod method, std::vector<std::string>& warnings);

/// How a material's bump texture is sampled, as drawn: "trilinear", "level0", "nearest", or for
/// Trilinear what the file's sampler says ("the file's sampler: mag nearest, min linear, no mips").
std::string describeBumpSampling(const Material& material);

/// An explicit --sampling for a scene read from a file: trilinear replaces the file's samplers
/// (linear, mipmapped; their wrap modes stay), with a note naming each material whose file asked
/// for something else. level0 and nearest apply as they do everywhere.
void overrideBumpSampling(Scene& scene, TextureSampling sampling, std::vector<std::string>& notes);

}  // namespace wrinkle
