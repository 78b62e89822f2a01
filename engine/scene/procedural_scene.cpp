#include "scene/procedural_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "scene/normal_map_file.h"
#include "scene/shapes.h"

namespace wrinkle {

namespace {
constexpr std::pair<ShapeKind, const char*> kShapes[] = {{ShapeKind::Plane, "plane"},
                                                         {ShapeKind::Sphere, "sphere"},
                                                         {ShapeKind::Torus, "torus"},
                                                         {ShapeKind::Cone, "cone"}};
constexpr std::pair<Displacement, const char*> kDisplacements[] = {{Displacement::Mesh, "mesh"},
                                                                   {Displacement::Tessellation, "tessellation"}};
}  // namespace

Result<ShapeKind> parseShape(std::string_view name) { return parseEnum<ShapeKind>(kShapes, "shape", name); }
const char* shapeName(ShapeKind shape) { return enumName<ShapeKind>(kShapes, shape); }

Result<Displacement> parseDisplacement(std::string_view name) {
  return parseEnum<Displacement>(kDisplacements, "displacement", name);
}
const char* displacementName(Displacement displacement) {
  return enumName<Displacement>(kDisplacements, displacement);
}

int tessellationBaseFor(int segments) {
  segments = std::max(segments, 1);
  return std::max(std::min(segments, kTessellationBase),
                  (segments + kMaxTessellationLevel - 1) / kMaxTessellationLevel);
}

int tessellationLevelFor(int segments) {
  const int base = tessellationBaseFor(segments);
  return std::clamp((std::max(segments, 1) + base - 1) / base, 1, kMaxTessellationLevel);
}

Camera defaultCamera(ShapeKind shape, float aspect) {
  if (shape == ShapeKind::Plane) return perspectiveCamera({0.0f, -0.6f, 2.6f}, {0, 0, 0}, 45.0f, aspect);
  if (shape == ShapeKind::Torus) return perspectiveCamera({0.0f, 2.4f, 3.0f}, {0, 0, 0}, 40.0f, aspect);
  if (shape == ShapeKind::Cone)
    return perspectiveCamera({0.0f, 1.4f, 3.0f}, {0, 0, 0}, 40.0f, aspect);
  return perspectiveCamera({0.0f, 0.4f, 3.2f}, {0, 0, 0}, 40.0f, aspect);
}

namespace {

// phi at the texel centres as 16-bit, normalized over its range: the height texture of
// blinn-height and surface-gradient. Returns the scale and offset that map t back to phi.
ImageData bakeHeightMap(const HeightDesc& height, int size, float& scale, float& offset) {
  std::vector<float> phi(std::size_t(size) * size);
  const HeightGrid grid(height, texelCentres(size));
  std::vector<HeightSample> row(static_cast<std::size_t>(size));
  for (int y = 0; y < size; ++y) {
    grid.row((float(y) + 0.5f) / float(size), row);
    for (int x = 0; x < size; ++x) phi[std::size_t(y) * size + x] = row[std::size_t(x)].h;
  }
  const auto [lo, hi] = std::minmax_element(phi.begin(), phi.end());
  offset = *lo;
  scale = std::max(*hi - *lo, 1e-12f);
  ImageData img = ImageData::make(size, size, 1, PixelType::U16);
  for (std::size_t i = 0; i < phi.size(); ++i)
    img.data<std::uint16_t>()[i] = static_cast<std::uint16_t>(std::lround(65535.0f * (phi[i] - offset) / scale));
  return img;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// The surface's points along a row of one v at the given us.
using SurfaceRow = std::function<void(float v, const std::vector<float>& us, SurfacePoint* out)>;

SurfaceRow pointByPoint(std::function<SurfacePoint(glm::vec2)> surface) {
  return [surface = std::move(surface)](float v, const std::vector<float>& us, SurfacePoint* out) {
    for (std::size_t i = 0; i < us.size(); ++i) out[i] = surface({us[i], v});
  };
}

// The sphere's rows through SphereRows, whose longitudes are kept while the us stay the same.
SurfaceRow sphereByRows(const SphereDesc& sphere) {
  auto rows = std::make_shared<std::optional<SphereRows>>();
  return [sphere, rows](float v, const std::vector<float>& us, SurfacePoint* out) {
    if (!*rows || !sameBits((*rows)->us(), us)) rows->emplace(sphere, us);
    (*rows)->row(v, out);
  };
}

// The dense mesh of the displaced method: every vertex moved by phi n, with the exact normal of the
// displaced surface (where that degenerates, at a pole, the undisplaced one). The shapes lay their
// vertices out in rows of one v, most rows with the same us: the heights come a row at a time
// from a HeightGrid of those us (the same numbers as evaluateHeight's, in a third of the time),
// and the surface's points a row at a time too.
void displace(MeshData& mesh, const HeightDesc& height, const SurfaceRow& surface) {
  std::optional<HeightGrid> grid;
  std::vector<float> us;
  std::vector<HeightSample> heights;
  std::vector<SurfacePoint> points;
  for (std::size_t begin = 0, end = 0; begin < mesh.vertexCount(); begin = end) {
    const float v = mesh.uvs[begin].y;
    for (end = begin; end < mesh.vertexCount() && mesh.uvs[end].y == v;) ++end;
    us.clear();
    for (std::size_t i = begin; i < end; ++i) us.push_back(mesh.uvs[i].x);
    if (!grid || !sameBits(grid->us(), us)) grid.emplace(height, us);
    heights.resize(end - begin);
    grid->row(v, heights);
    points.resize(end - begin);
    surface(v, us, points.data());
    for (std::size_t i = begin; i < end; ++i) {
      const SurfacePoint& sp = points[i - begin];
      const HeightSample& h = heights[i - begin];
      mesh.positions[i] = sp.position + h.h * sp.normal;
      const glm::vec3 n = displacedNormal(sp, h);
      mesh.normals[i] = std::isfinite(n.x) && glm::length(n) > 0.5f ? n : sp.normal;
    }
  }
}

}  // namespace

glm::vec2 textureUnitSize(const ProceduralSceneDesc& desc) {
  constexpr float kTwoPi = 2.0f * 3.14159265f;
  switch (desc.shape) {
    case ShapeKind::Plane:
      return glm::vec2(desc.plane.width, desc.plane.height) / desc.plane.uvScale;
    case ShapeKind::Sphere:
      return {kTwoPi * desc.sphere.radius, 0.5f * kTwoPi * desc.sphere.radius};
    case ShapeKind::Cone:
      return {kTwoPi * desc.cone.radius,
              std::sqrt(desc.cone.radius * desc.cone.radius + desc.cone.height * desc.cone.height)};
    case ShapeKind::Torus:
      return kTwoPi * glm::vec2(desc.torus.majorRadius + desc.torus.minorRadius, desc.torus.minorRadius);
  }
  return glm::vec2(1.0f);
}

namespace {

// What the CPU would have to evaluate of a shader height, which only the GPU can.
Status checkShaderHeight(const ProceduralSceneDesc& desc, const DrawRequirements& req, bool cpuDisplaced) {
  if (desc.height.function != HeightFunction::Shader) return {};
  if (cpuDisplaced) return Error{"a shader height displaces only on the GPU: use --displacement tessellation"};
  if (req.normalMap && !desc.bakedNormalMap && desc.normalMapFile.empty())
    return Error{"a shader height's normal map is baked on the GPU (render/height_bake.h): none was given"};
  return {};
}

}  // namespace

ProceduralBakeCache::HeightMap ProceduralBakeCache::heightMap(const std::string& key,
                                                              const std::function<HeightMap()>& bake) {
  if (auto it = heightMaps_.find(key); it != heightMaps_.end()) return ++reused_, it->second;
  ++baked_;
  return heightMaps_.emplace(key, bake()).first->second;
}

std::shared_ptr<const ImageData> ProceduralBakeCache::normalMap(
    const std::string& key, const std::function<std::shared_ptr<const ImageData>()>& bake) {
  if (auto it = normalMaps_.find(key); it != normalMaps_.end()) return ++reused_, it->second;
  ++baked_;
  return normalMaps_.emplace(key, bake()).first->second;
}

namespace {

// Everything a CPU bake of `height` depends on, exactly (floats in hexadecimal).
std::string bakeKey(const HeightDesc& height, int size, std::initializer_list<float> more) {
  std::ostringstream key;
  key << std::hexfloat << int(height.function) << ' ' << height.amplitude << ' ' << height.frequency << ' '
      << height.step << ' ' << height.referenceStep << ' ' << size;
  for (float f : more) key << ' ' << f;
  key << ' ' << height.shaderFile.string();
  return key.str();
}

ProceduralBakeCache::HeightMap heightMapOf(const ProceduralSceneDesc& desc, ProceduralBakeCache* bakes) {
  auto bake = [&desc] {
    ProceduralBakeCache::HeightMap m;
    m.image = std::make_shared<ImageData>(bakeHeightMap(desc.height, desc.normalMapSize, m.scale, m.offset));
    return m;
  };
  return bakes ? bakes->heightMap(bakeKey(desc.height, desc.normalMapSize, {}), bake) : bake();
}

std::shared_ptr<const ImageData> normalMapOf(const ProceduralSceneDesc& desc, glm::vec2 unitSize,
                                             ProceduralBakeCache* bakes) {
  auto bake = [&desc, unitSize]() -> std::shared_ptr<const ImageData> {
    return std::make_shared<ImageData>(bakeNormalMap(desc.height, desc.normalMapSize, desc.normalMapSize, unitSize.x,
                                                     unitSize.y, desc.normalMapFormat));
  };
  if (!bakes) return bake();
  return bakes->normalMap(
      bakeKey(desc.height, desc.normalMapSize, {unitSize.x, unitSize.y, float(int(desc.normalMapFormat))}), bake);
}

}  // namespace

Result<Scene> makeProceduralScene(const ProceduralSceneDesc& desc, ProceduralBakeCache* bakes) {
  Scene scene;
  SceneObject obj;
  obj.name = shapeName(desc.shape);
  const DrawRequirements req = requirementsOf(Material{.method = desc.method, .debugView = desc.debugView});
  const glm::vec2 unitSize = textureUnitSize(desc);  // the bake's slopes match the geometry
  const bool displacedGeometry = desc.displaceMesh || desc.method == BumpMethod::Displaced;
  const bool tessellated = displacedGeometry && desc.displacement == Displacement::Tessellation;
  // The CPU displaces a dense mesh; with tessellation the GPU displaces a coarse one.
  const bool displaced = displacedGeometry && !tessellated;
  if (Status s = checkShaderHeight(desc, req, displaced); !s) return s.error();
  const int dense = tessellated ? tessellationBaseFor(desc.displacedSegments) : desc.displacedSegments;
  SurfaceRow surface;
  if (desc.shape == ShapeKind::Plane) {
    PlaneDesc plane = desc.plane;
    if (displacedGeometry) plane.segmentsU = plane.segmentsV = dense;
    obj.mesh = makePlane(plane, req.tangents);
    surface = pointByPoint([plane](glm::vec2 uv) { return evaluatePlane(plane, uv); });
    obj.material.surface = {AnalyticSurface::Plane, {desc.plane.width, desc.plane.height}};
  } else if (desc.shape == ShapeKind::Sphere) {
    SphereDesc sphere = desc.sphere;
    if (displacedGeometry) sphere.segmentsU = 2 * dense, sphere.segmentsV = dense;
    obj.mesh = makeSphere(sphere, req.tangents);
    surface = sphereByRows(sphere);
    obj.material.surface = {AnalyticSurface::Sphere, {desc.sphere.radius, 0.0f}};
  } else if (desc.shape == ShapeKind::Cone) {
    ConeDesc cone = desc.cone;
    if (displacedGeometry) cone.segmentsU = 2 * dense, cone.segmentsV = dense;
    obj.mesh = makeCone(cone, req.tangents);
    surface = pointByPoint([cone](glm::vec2 uv) { return evaluateCone(cone, uv); });
    obj.material.surface = {AnalyticSurface::Cone, {desc.cone.radius, desc.cone.height}};
  } else {
    TorusDesc torus = desc.torus;
    if (displacedGeometry) torus.segmentsU = 2 * dense, torus.segmentsV = dense;
    obj.mesh = makeTorus(torus, req.tangents);
    surface = pointByPoint([torus](glm::vec2 uv) { return evaluateTorus(torus, uv); });
    obj.material.surface = {AnalyticSurface::Torus, {desc.torus.majorRadius, desc.torus.minorRadius}};
  }
  obj.material.height = desc.height;
  obj.material.method = desc.method;
  obj.material.heightFilter = desc.heightFilter;
  if (tessellated) obj.material.tessellationLevel = tessellationLevelFor(desc.displacedSegments);
  obj.material.bumpSampling = desc.bumpSampling;
  obj.material.precision = desc.precision;
  obj.material.debugView = desc.debugView;
  obj.material.debugScaleDeg = desc.debugScaleDeg;
  if (displaced) displace(obj.mesh, desc.height, surface);
  if (req.heightMap && desc.height.function != HeightFunction::Shader) {
    const ProceduralBakeCache::HeightMap map = heightMapOf(desc, bakes);
    obj.material.heightMap = map.image;
    obj.material.heightScale = map.scale;
    obj.material.heightOffset = map.offset;
  }
  obj.material.baseColor = {0.75f, 0.55f, 0.35f};
  if (req.normalMap) {
    if (desc.bakedNormalMap) {
      obj.material.normalMap = desc.bakedNormalMap;
      obj.material.normalMapFormat = normalMapVkFormat(desc.normalMapFormat);
    } else if (!desc.normalMapFile.empty()) {
      auto file = readNormalMapFile(desc.normalMapFile);
      if (!file) return file.error();
      obj.material.normalMapFormat = file->format;
      obj.material.normalMap = std::move(file->image);
      if (file->warning) scene.warnings.push_back(*file->warning);
    } else {
      obj.material.normalMap = normalMapOf(desc, unitSize, bakes);
      obj.material.normalMapFormat = normalMapVkFormat(desc.normalMapFormat);
    }
  }
  scene.objects.push_back(std::move(obj));
  scene.camera = defaultCamera(desc.shape, desc.aspect);
  scene.light.position = {-3.0f, 4.0f, 5.0f};
  return scene;
}

}  // namespace wrinkle
