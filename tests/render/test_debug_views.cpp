// The debug views (DebugView, scene/scene.h) against values known without the GPU: the plane's
// parameterization and tangent frame, the sphere's analytic normal, the normal map's texels, the
// normal AOV of the lit render, and the angle between the method's and the exact method's AOVs.
// Each view writes its raw value to the normal AOV and the shown value as the sRGB code 255 v.
#include <cmath>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "oracle.h"
#include "gltf/import.h"
#include "render/angle_stats.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 96;

struct Rendered {
  Scene scene;
  RenderResult result;
};

Rendered render(ProceduralSceneDesc desc, DebugView view, const Camera* camera = nullptr) {
  desc.debugView = view;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  if (camera) scene->camera = *camera;
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return {std::move(*scene), std::move(*r)};
}

// The shown value's code: v in [0, 1] stored as round(255 v), within one code.
void expectCodes(const ImageData& color, int x, int y, glm::vec3 shown) {
  const glm::vec3 got = pixelRgb(color, x, y);
  for (int c = 0; c < 3; ++c)
    ASSERT_NEAR(got[c], std::round(255.0 * std::clamp(double(shown[c]), 0.0, 1.0)), 1.0)
        << "channel " << c << " at " << x << "," << y;
}

// Where the eye-space ray of pixel (x, y) meets the plane z = 0 (world), or nothing outside it.
std::optional<glm::vec3> planeHit(const Camera& cam, int x, int y) {
  glm::vec3 o, d;
  pixelRay(cam, x, y, kSize, kSize, o, d);
  const glm::mat4 world = glm::inverse(cam.view);
  const glm::vec3 wo = glm::vec3(world * glm::vec4(o, 1.0f)), wd = glm::mat3(world) * d;
  const float t = -wo.z / wd.z;
  const glm::vec3 p = wo + t * wd;
  // The plane is 2 x 2; pixels near its edge may fall either way.
  if (t <= 0 || std::abs(p.x) > 0.98f || std::abs(p.y) > 0.98f) return std::nullopt;
  return p;
}

class DebugViews : public GpuTest {};

// The plane's (u, v) = (x / 2 + 1/2, 1/2 - y / 2) (shapes.cpp, evaluatePlane) at the point each
// pixel's ray meets it, seen at a slant.
TEST_F(DebugViews, UvOnThePlaneIsItsParameterization) {
  const Camera cam = perspectiveCamera({0.8f, -0.6f, 2.4f}, {0, 0, 0}, 50.0f, 1.0f);
  Rendered r = render({.shape = ShapeKind::Plane, .method = BumpMethod::Flat}, DebugView::Uv, &cam);
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const auto p = planeHit(cam, x, y);
      if (!p) continue;
      const glm::vec2 uv(p->x / 2.0f + 0.5f, 0.5f - p->y / 2.0f);
      const glm::vec4 aov = pixelNormal(r.result.normals, x, y);
      ASSERT_GE(aov.w, 0.5f) << x << "," << y;
      ASSERT_NEAR(aov.x, uv.x, 2e-3) << x << "," << y;
      ASSERT_NEAR(aov.y, uv.y, 2e-3) << x << "," << y;
      ASSERT_EQ(aov.z, 0.0f);
      expectCodes(r.result.color, x, y, glm::vec3(aov.x, aov.y, 0.0f));
      ++checked;
    }
  EXPECT_GT(checked, kSize * kSize / 4);
}

// The plane's tangent is +x and its bitangent cross(N, T) = +y (w = +1, shapes.cpp): in eye space,
// the view matrix's rotation of them.
TEST_F(DebugViews, TangentFrameOnThePlaneIsTheViewOfXAndY) {
  const Camera cam = perspectiveCamera({0.8f, -0.6f, 2.4f}, {0, 0, 0}, 50.0f, 1.0f);
  const ProceduralSceneDesc plane{.shape = ShapeKind::Plane, .method = BumpMethod::Flat};
  const glm::vec3 tangent = glm::normalize(glm::mat3(cam.view) * glm::vec3(1, 0, 0));
  const glm::vec3 bitangent = glm::normalize(glm::mat3(cam.view) * glm::vec3(0, 1, 0));
  Rendered t = render(plane, DebugView::Tangent, &cam), b = render(plane, DebugView::Bitangent, &cam),
           h = render(plane, DebugView::Handedness, &cam);
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!planeHit(cam, x, y)) continue;
      for (auto [got, want] : {std::pair{&t, tangent}, std::pair{&b, bitangent}}) {
        const glm::vec4 aov = pixelNormal(got->result.normals, x, y);
        ASSERT_LT(angleDegrees(glm::vec3(aov), want), 0.01) << x << "," << y;
        expectCodes(got->result.color, x, y, want * 0.5f + 0.5f);
      }
      ASSERT_EQ(pixelNormal(h.result.normals, x, y).x, 1.0f);
      expectCodes(h.result.color, x, y, {0, 1, 0});  // green: w = +1
      ++checked;
    }
  EXPECT_GT(checked, kSize * kSize / 4);
}

// The sphere's geometric normal is (p - c) / r at the point its ray meets the sphere (up to the
// mesh's facets: 128 x 64 segments).
TEST_F(DebugViews, GeometricNormalOfTheSphereIsTheAnalyticNormal) {
  const ProceduralSceneDesc sphere{.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap};
  Rendered r = render(sphere, DebugView::GeometricNormal);
  const Camera& cam = r.scene.camera;
  const glm::vec3 c = glm::vec3(cam.view * glm::vec4(0, 0, 0, 1));
  int checked = 0;
  double worst = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      glm::vec3 o, d;
      pixelRay(cam, x, y, kSize, kSize, o, d);
      const float b = glm::dot(d, o - c), disc = b * b - (glm::dot(o - c, o - c) - 1.0f);
      if (disc <= 0) continue;
      const glm::vec3 n = glm::normalize(o + (-b - std::sqrt(disc)) * d - c);
      if (glm::dot(n, -d) < 0.2f) continue;  // near the silhouette the facets decide coverage
      const glm::vec4 aov = pixelNormal(r.result.normals, x, y);
      ASSERT_GE(aov.w, 0.5f) << x << "," << y;
      worst = std::max(worst, angleDegrees(glm::vec3(aov), n));
      expectCodes(r.result.color, x, y, glm::vec3(aov) * 0.5f + 0.5f);
      ++checked;
    }
  EXPECT_GT(checked, kSize * kSize / 8);
  EXPECT_LT(worst, 1.0) << "degrees between the interpolated and the analytic normal";
}

// The shading-normal view's raw value is the normal AOV of the lit render, bit for bit.
TEST_F(DebugViews, ShadingNormalIsTheLitRendersNormal) {
  const ProceduralSceneDesc sphere{.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap};
  Rendered lit = render(sphere, DebugView::None), shown = render(sphere, DebugView::ShadingNormal);
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 want = pixelNormal(lit.result.normals, x, y), got = pixelNormal(shown.result.normals, x, y);
      ASSERT_EQ(want.w, got.w);
      if (want.w < 0.5f) continue;
      ASSERT_EQ(glm::vec3(want), glm::vec3(got)) << x << "," << y;
      expectCodes(shown.result.color, x, y, glm::vec3(want) * 0.5f + 0.5f);
      ++checked;
    }
  EXPECT_GT(checked, kSize * kSize / 4);
}

// Sampled nearest, the normal-texture view is the texel of the baked map under the pixel's (u, v).
TEST_F(DebugViews, NormalTextureIsTheTexelUnderThePixel) {
  const Camera cam = perspectiveCamera({0.3f, 0.2f, 2.6f}, {0, 0, 0}, 50.0f, 1.0f);
  const ProceduralSceneDesc plane{.shape = ShapeKind::Plane,
                                  .method = BumpMethod::NormalMap,
                                  .normalMapSize = 32,
                                  .bumpSampling = TextureSampling::Nearest};
  Rendered r = render(plane, DebugView::NormalTexture, &cam);
  const ImageData& map = *r.scene.objects[0].material.normalMap;
  ASSERT_EQ(map.type, PixelType::U8);
  int checked = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const auto p = planeHit(cam, x, y);
      if (!p) continue;
      const glm::vec2 texel = glm::vec2(p->x / 2.0f + 0.5f, 0.5f - p->y / 2.0f) * float(map.width);
      const glm::vec2 offEdge = glm::abs(texel - glm::round(texel));
      if (std::min(offEdge.x, offEdge.y) < 0.05f) continue;  // on a texel edge either texel is right
      const int tx = int(texel.x), ty = int(texel.y);
      const std::uint8_t* t = map.data<std::uint8_t>() + (std::size_t(ty) * map.width + tx) * map.channels;
      const glm::vec3 want(t[0], t[1], t[2]);
      const glm::vec4 aov = pixelNormal(r.result.normals, x, y);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(aov[c] * 255.0f, want[c], 1e-3) << x << "," << y;
      expectCodes(r.result.color, x, y, want / 255.0f);
      ++checked;
    }
  EXPECT_GT(checked, kSize * kSize / 8);
}

// The angle-error view is the angle between the method's normal AOV and the exact method's, the
// comparison `wrinkle bench` makes, per pixel; its heat map is heatColor() of it over the scale.
TEST_F(DebugViews, AngleErrorIsTheAngleToTheExactMethodsNormal) {
  for (BumpMethod method : {BumpMethod::NormalMap, BumpMethod::BlinnHeight, BumpMethod::Flat}) {
    const ProceduralSceneDesc sphere{.shape = ShapeKind::Sphere, .method = method};
    ProceduralSceneDesc exact = sphere;
    exact.method = BumpMethod::Exact;
    Rendered lit = render(sphere, DebugView::None), truth = render(exact, DebugView::None),
             shown = render(sphere, DebugView::AngleError);
    std::vector<double> cpu;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const glm::vec4 a = pixelNormal(lit.result.normals, x, y), b = pixelNormal(truth.result.normals, x, y);
        const glm::vec4 got = pixelNormal(shown.result.normals, x, y);
        ASSERT_EQ(a.w, got.w);
        if (a.w < 0.5f || b.w < 0.5f) continue;
        const double want = angleDegrees(glm::vec3(a), glm::vec3(b));
        cpu.push_back(want);
        // acos in double of float normals: good to about 0.02 degrees near 0.
        ASSERT_NEAR(got.x, want, 0.03) << bumpMethodName(method) << " at " << x << "," << y;
        const double scale = Material{}.debugScaleDeg;
        expectCodes(shown.result.color, x, y, glm::vec3(heatColor(got.x / scale)) / 255.0f);
      }
    const AngleStats fromView = angleErrorStats(shown.result.normals), fromAovs = angleStats(cpu);
    EXPECT_EQ(fromView.pixels, fromAovs.pixels);
    EXPECT_NEAR(fromView.mean, fromAovs.mean, 0.01) << bumpMethodName(method);
    EXPECT_NEAR(fromView.max, fromAovs.max, 0.05) << bumpMethodName(method);
    EXPECT_GT(fromView.mean, 0.05) << bumpMethodName(method) << ": no error at all is not a comparison";
  }
}

// The exact method against itself: no angle, black.
TEST_F(DebugViews, AngleErrorOfTheExactMethodIsZero) {
  Rendered r = render({.shape = ShapeKind::Torus, .method = BumpMethod::Exact}, DebugView::AngleError);
  const AngleStats s = angleErrorStats(r.result.normals);
  EXPECT_GT(s.pixels, kSize * kSize / 8);
  EXPECT_LT(s.max, 1e-3);
}

// On NormalTangentMirrorTest the handedness view is the sign of the file's TANGENT w under each
// pixel (interpolated over the triangle the pixel's ray meets, tests/support/oracle.h): the
// mirrored cells red (-1), the others green (+1).
TEST_F(DebugViews, HandednessIsTheSignOfTheFilesTangentW) {
  auto scene = loadGltf(WRINKLE_ASSETS_DIR "/gltf/NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf");
  ASSERT_TRUE(scene) << scene.error().message;
  for (SceneObject& o : scene->objects) o.material.debugView = DebugView::Handedness;
  // The oracle culls back faces; a double-sided material's are drawn: seen through the triangles
  // wound the other way.
  std::vector<SceneObject> targets = scene->objects;
  for (const SceneObject& o : scene->objects) {
    if (!o.material.doubleSided) continue;
    SceneObject back = o;
    for (std::size_t i = 0; i + 2 < back.mesh.indices.size(); i += 3)
      std::swap(back.mesh.indices[i + 1], back.mesh.indices[i + 2]);
    targets.push_back(std::move(back));
  }
  scene->camera = orthographicCamera({0, 0, -5}, {0, 0, 0}, 1.3f, 1.0f);  // its front faces -Z
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
  ASSERT_TRUE(r) << r.error().message;
  int counts[2] = {0, 0};  // -1, +1
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      glm::vec3 o, d;
      pixelRay(scene->camera, x, y, kSize, kSize, o, d);
      std::optional<Hit> nearest;
      float mirror = 1.0f;
      for (const SceneObject& obj : targets)
        if (auto hit = intersect(obj, scene->camera.view, o, d); hit && (!nearest || hit->t < nearest->t)) {
          nearest = hit;
          mirror = glm::determinant(glm::mat3(scene->camera.view * obj.model)) < 0 ? -1.0f : 1.0f;
        }
      // Where w changes sign across a triangle the pixel may fall either way.
      if (!nearest || std::abs(nearest->tangentView.w) < 0.99f || nearest->minBarycentric < 0.02f) continue;
      const glm::vec4 aov = pixelNormal(r->normals, x, y);
      ASSERT_GE(aov.w, 0.5f) << x << "," << y;
      const float want = nearest->tangentView.w * mirror < 0 ? -1.0f : 1.0f;
      ASSERT_EQ(aov.x, want) << x << "," << y;
      expectCodes(r->color, x, y, want > 0 ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0));
      ++counts[want > 0];
    }
  EXPECT_GT(counts[0], kSize * kSize / 50) << "no mirrored pixels";
  EXPECT_GT(counts[1], kSize * kSize / 50) << "no unmirrored pixels";
}

// What a view needs and the scene lacks is an error naming the view, not a picture.
TEST_F(DebugViews, ViewsTheSceneCannotShowAreRefused) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Plane, .method = BumpMethod::BlinnAnalytic,
                                    .debugView = DebugView::NormalTexture});
  ASSERT_TRUE(scene);
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 16, .height = 16});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("normal-texture debug view needs a method that reads a normal map"),
            std::string::npos)
      << r.error().message;
  scene->objects[0].material.debugView = DebugView::AngleError;
  scene->objects[0].material.surface = {};  // as a mesh from a file
  r = renderOffscreen(gpu(), compiler(), *scene, {.width = 16, .height = 16});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("angle-error debug view needs the exact surface"), std::string::npos)
      << r.error().message;
}

}  // namespace
}  // namespace wrinkle::test
