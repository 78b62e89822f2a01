// The built-in scenes: a procedural plane or sphere with a bump method, a normal map baked from a
// procedural height (or read from a file), one light and a camera. Front ends (CLI, viewer) build
// their default scene here so they all render the same thing.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/error.h"
#include "scene/height.h"
#include "scene/scene.h"
#include "scene/shapes.h"

namespace wrinkle {

enum class ShapeKind { Plane, Sphere, Torus, Cone };

/// How the displaced method (and displaceMesh) gets its geometry: a dense mesh displaced on the CPU,
/// or a coarse one tessellated and displaced on the GPU (Material::tessellationLevel).
enum class Displacement { Mesh, Tessellation };
Result<Displacement> parseDisplacement(std::string_view name);
const char* displacementName(Displacement displacement);

/// GPU displacement splits a coarse mesh: the coarse mesh has tessellationBaseFor(segments)
/// segments (per side of the plane; the sphere and torus have twice as many around u) and each
/// triangle is split tessellationLevelFor(segments) times per edge, so base * level = segments for
/// powers of two. The level stays at most kMaxTessellationLevel: lavapipe (Mesa 22.3) drops whole
/// patches at level 16 (15 is still whole), so finer surfaces get a finer coarse mesh instead.
constexpr int kTessellationBase = 16;
constexpr int kMaxTessellationLevel = 8;
int tessellationBaseFor(int segments);
int tessellationLevelFor(int segments);
Result<ShapeKind> parseShape(std::string_view name);
const char* shapeName(ShapeKind shape);

struct ProceduralSceneDesc {
  ShapeKind shape = ShapeKind::Sphere;
  BumpMethod method = BumpMethod::NormalMap;
  HeightDesc height{.function = HeightFunction::Bumps, .amplitude = 0.02f, .frequency = 12.0f};
  int normalMapSize = 512;  // texels per side of the baked map
  NormalMapFormat normalMapFormat = NormalMapFormat::Rgb8;
  std::filesystem::path normalMapFile;  // when set: read instead of baked
  // When set: the normal map, in normalMapFormat, instead of the CPU's bake (a shader height's,
  // which only the GPU evaluates: render/height_bake.h). Required for a shader height's
  // normal-map methods.
  std::shared_ptr<const ImageData> bakedNormalMap;
  float aspect = 1.0f;                  // of the target, for the camera
  SphereDesc sphere{.radius = 1.0f, .segmentsU = 128, .segmentsV = 64};
  PlaneDesc plane{.width = 2.0f, .height = 2.0f, .segmentsU = 1, .segmentsV = 1};
  // The displaced method (and displaceMesh): segments per side of the dense mesh moved by phi n.
  int displacedSegments = 256;
  bool displaceMesh = false;  // displace the mesh whatever the method (the exact normal of it)
  Displacement displacement = Displacement::Mesh;
  HeightFilter heightFilter = HeightFilter::Central;
  TextureSampling bumpSampling = TextureSampling::Trilinear;
  ShadingPrecision precision = ShadingPrecision::Fp32;
  DebugView debugView = DebugView::None;  // what the material shows (Material::debugView)
  float debugScaleDeg = Material{}.debugScaleDeg;
  TorusDesc torus{.majorRadius = 1.0f, .minorRadius = 0.4f, .segmentsU = 128, .segmentsV = 64};
  ConeDesc cone{.radius = 0.8f, .height = 1.6f, .segmentsU = 128, .segmentsV = 32};
};

/// The camera each built-in shape is shown with by default (perspective, from the front-right).
Camera defaultCamera(ShapeKind shape, float aspect);

/// Surface units spanned by one unit of u and of v on the shape, which a bake of its normal map
/// divides the height's slopes by: exact for the plane; for the sphere, cone and torus exact on
/// the equator, base rim and outer equator, as for any single texture-space bake.
glm::vec2 textureUnitSize(const ProceduralSceneDesc& desc);

/// The CPU's bakes shared by the scenes of a batch (wrinkle golden's cases): the height map of a
/// height at a size, and the normal map of a height at a size, texel spacing and format, each baked
/// once and handed to every later scene that asks for the same (the same pixels, not copied: the
/// render cache then finds their textures at once). One per batch; it keeps what it baked.
class ProceduralBakeCache {
 public:
  struct HeightMap {
    std::shared_ptr<const ImageData> image;
    float scale = 1.0f, offset = 0.0f;  // Material::heightScale, heightOffset
  };
  /// `bake` runs only when nothing was baked for `key` before.
  HeightMap heightMap(const std::string& key, const std::function<HeightMap()>& bake);
  std::shared_ptr<const ImageData> normalMap(const std::string& key,
                                             const std::function<std::shared_ptr<const ImageData>()>& bake);
  int baked() const { return baked_; }
  int reused() const { return reused_; }

 private:
  std::map<std::string, HeightMap> heightMaps_;
  std::map<std::string, std::shared_ptr<const ImageData>> normalMaps_;
  int baked_ = 0, reused_ = 0;
};

/// A shader height (HeightFunction::Shader) displaces only by tessellation and takes its normal
/// map from bakedNormalMap: anything else is an Error that says so. With `bakes`, the height and
/// normal maps come from it (the same pixels as baked here).
Result<Scene> makeProceduralScene(const ProceduralSceneDesc& desc, ProceduralBakeCache* bakes = nullptr);

}  // namespace wrinkle
