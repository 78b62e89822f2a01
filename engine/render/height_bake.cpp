#include "render/height_bake.h"

#include "render/renderer.h"
#include "scene/shapes.h"

namespace wrinkle {

Result<NormalField> bakeShaderHeightNormals(Context& ctx, ShaderCompiler& compiler,
                                            const HeightDesc& height, int width, int height_px,
                                            glm::vec2 unitSize, std::chrono::milliseconds timeout,
                                            RenderCache* cache) {
  // The plane's eye-space normal, looking down -Z with +Y up, is its object-space normal: with
  // f_u = (U, 0, 0) and f_v = (0, -V, 0) the exact normal of f + phi n is normalize(-phi_u / U,
  // phi_v / V, 1), the tangent-space normal (x along +u, y image-up) a bake stores.
  const PlaneDesc plane{.width = unitSize.x, .height = unitSize.y};
  SceneObject obj{.name = "heightBake", .mesh = makePlane(plane, false)};
  obj.material.method = BumpMethod::Exact;
  obj.material.height = height;
  obj.material.surface = {AnalyticSurface::Plane, {plane.width, plane.height}};
  Scene scene;
  scene.objects.push_back(std::move(obj));
  // One pixel per texel: the view is the plane, so pixel centres fall on texel centres.
  scene.camera = orthographicCamera({0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, 0.5f * unitSize.y,
                                    unitSize.x / unitSize.y, 0.5f, 1.5f);
  auto rendered = renderOffscreen(ctx, compiler, scene,
                                  {.width = std::uint32_t(width),
                                   .height = std::uint32_t(height_px),
                                   .normalAov = true,
                                   .timeout = timeout,
                                   .cache = cache});
  if (!rendered) return rendered.error();
  NormalField field{.width = width, .height = height_px};
  field.normals.reserve(std::size_t(width) * std::size_t(height_px));
  const float* p = rendered->normals.data<float>();
  for (std::size_t i = 0; i < std::size_t(width) * std::size_t(height_px); ++i)
    field.normals.emplace_back(p[4 * i], p[4 * i + 1], p[4 * i + 2]);
  return field;
}

Result<ImageData> bakeShaderHeightNormalMap(Context& ctx, ShaderCompiler& compiler,
                                            const HeightDesc& height, int size, glm::vec2 unitSize,
                                            NormalMapFormat format,
                                            std::chrono::milliseconds timeout, RenderCache* cache) {
  auto field = bakeShaderHeightNormals(ctx, compiler, height, size, size, unitSize, timeout, cache);
  if (!field) return field.error();
  return encodeNormals(*field, format, NormalConvention::OpenGl, NormalMapAlpha::Opaque);
}

}  // namespace wrinkle
