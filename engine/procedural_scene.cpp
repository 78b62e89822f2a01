#include "procedural_scene.h"

#include <memory>

#include "shapes.h"

namespace wrinkle {

Result<ShapeKind> parseShape(std::string_view name) {
  if (name == "plane") return ShapeKind::Plane;
  if (name == "sphere") return ShapeKind::Sphere;
  return Error{"unknown shape '" + std::string(name) + "' (choose plane or sphere)"};
}

const char* shapeName(ShapeKind shape) { return shape == ShapeKind::Plane ? "plane" : "sphere"; }

Camera defaultCamera(ShapeKind shape, float aspect) {
  if (shape == ShapeKind::Plane) return perspectiveCamera({0.0f, -0.6f, 2.6f}, {0, 0, 0}, 45.0f, aspect);
  return perspectiveCamera({0.0f, 0.4f, 3.2f}, {0, 0, 0}, 40.0f, aspect);
}

Result<Scene> makeProceduralScene(const ProceduralSceneDesc& desc) {
  Scene scene;
  SceneObject obj;
  obj.name = shapeName(desc.shape);
  const DrawRequirements req = requirementsOf(Material{.method = desc.method});
  // Surface units spanned by one unit of u and of v, so the baked slopes match the geometry (exact
  // for the plane; for the sphere exact at the equator, as for any single texture-space bake).
  float uSize = 0, vSize = 0;
  if (desc.shape == ShapeKind::Plane) {
    obj.mesh = makePlane(desc.plane, req.tangents);
    uSize = desc.plane.width / desc.plane.uvScale;
    vSize = desc.plane.height / desc.plane.uvScale;
  } else {
    obj.mesh = makeSphere(desc.sphere, req.tangents);
    uSize = 2.0f * 3.14159265f * desc.sphere.radius;
    vSize = 3.14159265f * desc.sphere.radius;
  }
  obj.material.method = desc.method;
  obj.material.baseColor = {0.75f, 0.55f, 0.35f};
  if (req.normalMap) {
    if (!desc.normalMapFile.empty()) {
      auto img = readImage(desc.normalMapFile);
      if (!img) return img.error();
      if (img->channels < 3)
        return Error{desc.normalMapFile.string() + ": a normal map needs 3 or 4 channels, it has " +
                     std::to_string(img->channels)};
      obj.material.normalMapFormat = img->type == PixelType::U8 ? VK_FORMAT_R8G8B8A8_UNORM
                                     : img->type == PixelType::U16 ? VK_FORMAT_R16G16B16A16_UNORM
                                                                   : VK_FORMAT_R16G16B16A16_SFLOAT;
      obj.material.normalMap = std::make_shared<ImageData>(std::move(*img));
    } else {
      obj.material.normalMap = std::make_shared<ImageData>(bakeNormalMap(
          desc.height, desc.normalMapSize, desc.normalMapSize, uSize, vSize, desc.normalMapFormat));
      obj.material.normalMapFormat = desc.normalMapFormat == NormalMapFormat::Rgb8
                                         ? VK_FORMAT_R8G8B8A8_UNORM
                                         : VK_FORMAT_R16G16B16A16_UNORM;
    }
  }
  scene.objects.push_back(std::move(obj));
  scene.camera = defaultCamera(desc.shape, desc.aspect);
  scene.light.position = {-3.0f, 4.0f, 5.0f};
  return scene;
}

}  // namespace wrinkle
