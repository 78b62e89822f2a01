// A dense draw split into render passes (RenderOptions::maxTrianglesPerPass, on a CPU device):
// as many passes as the limit asks for, and the same pixels, colour and normal AOV, as one pass.
// Two objects that overlap and hide each other in turn show that depth carries over from pass to
// pass (a pass that cleared or dropped it would draw the hidden parts).
#include <cstring>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"

namespace wrinkle::test {
namespace {

class RenderPassesTest : public GpuTest {};

bool cpuDevice() { return gpu().deviceSummary().type == VK_PHYSICAL_DEVICE_TYPE_CPU; }

// The displaced plane at 128 segments (32,768 triangles), and a displaced sphere (128 x 64
// segments, 16,128 triangles) drawn after it, through it: the plane hides parts of the sphere.
Scene overlapping() {
  auto plane = makeProceduralScene(
      {.shape = ShapeKind::Plane,
       .method = BumpMethod::Displaced,
       .height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 3.0f},
       .displacedSegments = 128});
  auto sphere = makeProceduralScene(
      {.shape = ShapeKind::Sphere,
       .method = BumpMethod::Displaced,
       .height = {.function = HeightFunction::Bumps, .amplitude = 0.02f, .frequency = 6.0f},
       .displacedSegments = 64});
  EXPECT_TRUE(plane && sphere);
  Scene scene = std::move(*plane);
  SceneObject ball = std::move(sphere->objects.front());
  // Its centre behind the plane: the cap in front of the plane shows, the rest of its front half
  // is hidden by the plane, which was drawn first, in earlier passes.
  ball.model =
      glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -0.3f)), glm::vec3(0.6f));
  scene.objects.push_back(std::move(ball));
  return scene;
}

RenderResult render(const Scene& scene, std::uint32_t maxTrianglesPerPass) {
  auto r = renderOffscreen(
      gpu(), compiler(), scene,
      {.width = 96, .height = 96, .normalAov = true, .maxTrianglesPerPass = maxTrianglesPerPass});
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : RenderResult{};
}

TEST_F(RenderPassesTest, ADenseDrawInPartsHasThePixelsOfOnePass) {
  const Scene scene = overlapping();
  const RenderResult whole = render(scene, 0);
  ASSERT_FALSE(whole.color.pixels.empty());
  EXPECT_EQ(whole.passes, 1);
  // (limit, passes on a CPU device): the plane's 32,768 triangles and then the sphere's 16,128,
  // 48,896 in all, in passes of the limit (the sphere's first part in the plane's last pass).
  const std::pair<std::uint32_t, int> limits[] = {{16384, 3}, {5000, 10}, {1000, 49}, {48896, 1}};
  for (const auto& [limit, passes] : limits) {
    const RenderResult parts = render(scene, limit);
    EXPECT_EQ(parts.passes, cpuDevice() ? passes : 1) << "limit " << limit;
    EXPECT_EQ(parts.color.pixels, whole.color.pixels) << "colour, limit " << limit;
    EXPECT_EQ(parts.normals.pixels, whole.normals.pixels) << "normal AOV, limit " << limit;
  }
}

// The scene's premise: both objects are in view, and the plane hides some of the sphere's front
// (drawn without a depth buffer, the sphere would cover more).
TEST_F(RenderPassesTest, ThePlaneHidesPartOfTheSphere) {
  const Scene both = overlapping();
  Scene plane = both, sphere = both;
  plane.objects.pop_back();
  sphere.objects.erase(sphere.objects.begin());
  const RenderResult a = render(both, 0), p = render(plane, 0), s = render(sphere, 0);
  ASSERT_FALSE(a.color.pixels.empty());
  EXPECT_NE(a.color.pixels, p.color.pixels) << "the sphere does not show";
  // Where the sphere alone covers a pixel, the pair shows the plane's normal in some of them.
  std::size_t sphereCovers = 0, planeInFront = 0;
  const float* na = a.normals.data<float>();
  const float* ns = s.normals.data<float>();
  const float* np = p.normals.data<float>();
  for (std::size_t i = 0; i < std::size_t(a.normals.width) * a.normals.height; ++i) {
    if (ns[4 * i + 3] < 0.5f) continue;
    ++sphereCovers;
    planeInFront +=
        np[4 * i + 3] > 0.5f && std::memcmp(na + 4 * i, np + 4 * i, 3 * sizeof(float)) == 0;
  }
  EXPECT_GT(sphereCovers, 500u);
  EXPECT_GT(planeInFront, 100u) << "of " << sphereCovers << " pixels the sphere covers";
}

// The default limit splits the displaced method's mesh at its default density on a CPU device.
TEST_F(RenderPassesTest, TheDefaultLimitSplitsTheDisplacedMethodsMesh) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Plane, .method = BumpMethod::Displaced});
  ASSERT_TRUE(scene) << scene.error().message;
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 32, .height = 32});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->passes, cpuDevice() ? 8 : 1);  // 256^2 cells, two triangles each, 16,384 a pass
}

}  // namespace
}  // namespace wrinkle::test
