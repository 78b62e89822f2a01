// Scene descriptions: the names of methods and options round-trip, and requirementsOf() asks for a
// bump texture's options only where the material has a bump texture.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>

#include <glm/gtc/matrix_access.hpp>

#include "scene/height.h"
#include "scene/procedural_scene.h"
#include "scene/scene.h"
#include "scene/shapes.h"

namespace wrinkle {
namespace {

bool sameBits(glm::vec3 a, glm::vec3 b) {
  for (int k = 0; k < 3; ++k)
    if (std::bit_cast<std::uint32_t>(a[k]) != std::bit_cast<std::uint32_t>(b[k])) return false;
  return true;
}

// The displaced method's dense mesh, point by point: each vertex of the undisplaced shape moved by
// its own evaluateHeight along the normal, with displacedNormal (the definition the row-wise
// evaluation of makeProceduralScene must give bit for bit).
TEST(ProceduralSceneTest, DisplacedVerticesAreTheirOwnHeightsBitForBit) {
  constexpr int kDense = 20;  // not a power of two: uv sums that float does not hold exactly
  for (ShapeKind shape : {ShapeKind::Plane, ShapeKind::Sphere, ShapeKind::Torus, ShapeKind::Cone}) {
    for (HeightFunction function :
         {HeightFunction::Sines, HeightFunction::Bumps, HeightFunction::Bricks}) {
      ProceduralSceneDesc desc{
          .shape = shape, .method = BumpMethod::Displaced, .displacedSegments = kDense};
      desc.height = {.function = function, .amplitude = 0.05f, .frequency = 3.0f};
      auto scene = makeProceduralScene(desc);
      ASSERT_TRUE(scene) << scene.error().message;
      const MeshData& got = scene->objects.at(0).mesh;
      MeshData want;
      std::function<SurfacePoint(glm::vec2)> surface;
      if (shape == ShapeKind::Plane) {
        PlaneDesc d = desc.plane;
        d.segmentsU = d.segmentsV = kDense;
        want = makePlane(d, false), surface = [d](glm::vec2 uv) { return evaluatePlane(d, uv); };
      } else if (shape == ShapeKind::Sphere) {
        SphereDesc d = desc.sphere;
        d.segmentsU = 2 * kDense, d.segmentsV = kDense;
        want = makeSphere(d, false), surface = [d](glm::vec2 uv) { return evaluateSphere(d, uv); };
      } else if (shape == ShapeKind::Torus) {
        TorusDesc d = desc.torus;
        d.segmentsU = 2 * kDense, d.segmentsV = kDense;
        want = makeTorus(d, false), surface = [d](glm::vec2 uv) { return evaluateTorus(d, uv); };
      } else {
        ConeDesc d = desc.cone;
        d.segmentsU = 2 * kDense, d.segmentsV = kDense;
        want = makeCone(d, false), surface = [d](glm::vec2 uv) { return evaluateCone(d, uv); };
      }
      ASSERT_EQ(got.vertexCount(), want.vertexCount());
      int differ = 0;
      for (std::size_t i = 0; i < want.vertexCount(); ++i) {
        const SurfacePoint sp = surface(want.uvs[i]);
        const HeightSample h = evaluateHeight(desc.height, want.uvs[i]);
        const glm::vec3 n = displacedNormal(sp, h);
        const glm::vec3 normal = std::isfinite(n.x) && glm::length(n) > 0.5f ? n : sp.normal;
        differ += sameBits(got.positions[i], sp.position + h.h * sp.normal) &&
                          sameBits(got.normals[i], normal)
                      ? 0
                      : 1;
      }
      EXPECT_EQ(differ, 0) << shapeName(shape) << " " << heightFunctionName(function);
      EXPECT_TRUE(got.indices == want.indices);
    }
  }
}

TEST(SceneNamesTest, OptionNamesRoundTrip) {
  for (HeightFilter f : {HeightFilter::Forward, HeightFilter::Central, HeightFilter::Sobel, HeightFilter::Gather}) {
    auto p = parseHeightFilter(heightFilterName(f));
    ASSERT_TRUE(p) << heightFilterName(f);
    EXPECT_EQ(*p, f);
  }
  for (TextureSampling s : {TextureSampling::Trilinear, TextureSampling::Level0, TextureSampling::Nearest}) {
    auto p = parseTextureSampling(textureSamplingName(s));
    ASSERT_TRUE(p) << textureSamplingName(s);
    EXPECT_EQ(*p, s);
  }
  for (ShadingPrecision s : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
    auto p = parseShadingPrecision(shadingPrecisionName(s));
    ASSERT_TRUE(p) << shadingPrecisionName(s);
    EXPECT_EQ(*p, s);
  }
  for (const char* bad : {"", "bilinear", "FP16", "gather "}) {
    EXPECT_FALSE(parseTextureSampling(bad)) << bad;
    EXPECT_FALSE(parseShadingPrecision(bad)) << bad;
  }
  auto e = parseHeightFilter("median");
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().message.find("gather"), std::string::npos) << "the message lists the choices";
}

TEST(RequirementsTest, BumpTextureOptionsOnlyWithABumpTexture) {
  Material m;
  m.bumpSampling = TextureSampling::Nearest;
  m.normalMapFormat = VK_FORMAT_R8G8_UNORM;
  m.precision = ShadingPrecision::Fp16;
  m.method = BumpMethod::Flat;
  DrawRequirements r = requirementsOf(m);
  EXPECT_EQ(r.bumpSampling, TextureSampling::Trilinear) << "flat reads no bump texture";
  EXPECT_FALSE(r.normalMapTwoChannel);
  EXPECT_TRUE(r.fp16) << "precision applies to every method's shading";
  m.method = BumpMethod::BlinnAnalytic;
  EXPECT_EQ(requirementsOf(m).bumpSampling, TextureSampling::Trilinear);
  m.method = BumpMethod::SurfaceGradient;
  r = requirementsOf(m);
  EXPECT_EQ(r.bumpSampling, TextureSampling::Nearest);
  EXPECT_FALSE(r.normalMapTwoChannel) << "a height map is not a normal map";
  m.method = BumpMethod::NormalMapCotangent;
  r = requirementsOf(m);
  EXPECT_EQ(r.bumpSampling, TextureSampling::Nearest);
  EXPECT_TRUE(r.normalMapTwoChannel);
  m.normalMapFormat = VK_FORMAT_R8G8B8A8_UNORM;
  EXPECT_FALSE(requirementsOf(m).normalMapTwoChannel);
}

// A camera looking straight down or up (the default up +Y parallel to the view) must still see
// its target, with the image's top where the nearby views put it: -Z looking down, +Z up.
TEST(CameraTest, StraightDownAndUpStillSeeTheTarget) {
  struct Case {
    glm::vec3 eye;
    glm::vec3 worldUpOnScreen;  // the world direction that ends up at the image's top
  };
  for (const Case& c : {Case{{0, 5, 0}, {0, 0, -1}}, Case{{0, -5, 0}, {0, 0, 1}},
                        Case{{0, 5, 0.001f}, {0, 0, -1}}}) {
    for (const Camera& cam : {perspectiveCamera(c.eye, {0, 0, 0}, 40.0f, 1.0f),
                              orthographicCamera(c.eye, {0, 0, 0}, 1.0f, 1.0f)}) {
      const glm::vec4 target = cam.view * glm::vec4(0, 0, 0, 1);
      ASSERT_TRUE(std::isfinite(target.x) && std::isfinite(target.y) && std::isfinite(target.z))
          << "eye " << c.eye.y << ": the view matrix is not finite";
      EXPECT_NEAR(target.x, 0.0f, 1e-4f);
      EXPECT_NEAR(target.y, 0.0f, 1e-4f);
      EXPECT_NEAR(target.z, -5.0f, 1e-3f) << "the target is 5 units down the view axis";
      const glm::vec3 up = glm::vec3(cam.view * glm::vec4(c.worldUpOnScreen, 0));
      EXPECT_NEAR(up.y, 1.0f, 1e-3f) << "eye " << c.eye.y;
    }
  }
}

}  // namespace
}  // namespace wrinkle
