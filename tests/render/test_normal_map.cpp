// A normal map that encodes the unperturbed normal must give the flat image: exactly enough for a
// 16-bit map, within the tilt that 8-bit quantisation implies for (128,128,255), and a texel that
// decodes to nearly nothing must fall back to the geometric normal without NaN.
#include <cmath>
#include <map>
#include <memory>

#include "geometry/bake.h"
#include "gpu_test.h"
#include "oracle.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"
#include "temp_dir.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 160;

Scene sphereScene(BumpMethod method) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = method};
  desc.sphere = {.radius = 1.0f, .segmentsU = 64, .segmentsV = 32};
  desc.normalMapSize = 8;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  return std::move(*scene);
}

RenderResult render(const Scene& scene) {
  auto r = renderOffscreen(gpu(), compiler(), scene, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return std::move(*r);
}

RenderResult renderWithConstantMap(glm::u16vec3 rgb, NormalMapFormat format) {
  Scene scene = sphereScene(BumpMethod::NormalMap);
  Material& m = scene.objects[0].material;
  m.normalMap = std::make_shared<ImageData>(constantNormalMap(16, 16, rgb, format));
  m.normalMapFormat = format == NormalMapFormat::Rgb8 ? VK_FORMAT_R8G8B8A8_UNORM : VK_FORMAT_R16G16B16A16_UNORM;
  return render(scene);
}

struct Diff {
  double maxCode = 0;
  int covered = 0;
  double maxAngle = 0, minAngle = 1e9, sumAngle = 0;
  int nonFinite = 0;
};

Diff difference(const RenderResult& a, const RenderResult& b) {
  Diff d;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 na = pixelNormal(a.normals, x, y), nb = pixelNormal(b.normals, x, y);
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(na[k]) || !std::isfinite(nb[k])) ++d.nonFinite;
      const glm::vec3 ca = pixelRgb(a.color, x, y), cb = pixelRgb(b.color, x, y);
      for (int k = 0; k < 3; ++k) d.maxCode = std::max(d.maxCode, double(std::abs(ca[k] - cb[k])));
      if (na.w > 0.5f && nb.w > 0.5f) {
        const double angle = angleDegrees(glm::vec3(na), glm::vec3(nb));
        d.maxAngle = std::max(d.maxAngle, angle);
        d.minAngle = std::min(d.minAngle, angle);
        d.sumAngle += angle;
        ++d.covered;
      }
    }
  return d;
}

class FlatNormalMap : public GpuTest {};

TEST_F(FlatNormalMap, SixteenBitFlatMapGivesTheFlatImageWithinOneCode) {
  const RenderResult flat = render(sphereScene(BumpMethod::Flat));
  // 32768/65535 decodes to 2 * 32768/65535 - 1 = 1.5e-5: a tilt of 0.0012 degrees.
  const RenderResult mapped = renderWithConstantMap({32768, 32768, 65535}, NormalMapFormat::Rgb16);
  const Diff d = difference(flat, mapped);
  EXPECT_GT(d.covered, kSize * kSize / 4);
  EXPECT_EQ(d.nonFinite, 0);
  EXPECT_LE(d.maxCode, 1.0);
  EXPECT_LT(d.maxAngle, 0.01);
}

// (128,128,255) decodes to normalize(e, e, 1) with e = 2 * 128/255 - 1 = 1/255: the shading normal
// sits on a cone of half-angle theta0 = atan(sqrt(2)/255) = 0.3177 degrees around the flat normal.
// The tolerance for each pixel is what that tilt can change: the largest difference of the encoded
// colour over 32 directions on that cone (with the pixel's own V and L from the CPU ray cast), plus
// one code for the two images' rounding.
TEST_F(FlatNormalMap, EightBitMidGreyMapTiltsByTheQuantisationAngleAndNoMore) {
  const double theta0 = glm::degrees(std::atan(std::sqrt(2.0) / 255.0));
  Scene flatScene = sphereScene(BumpMethod::Flat);
  const RenderResult flat = render(flatScene);
  const RenderResult mapped = renderWithConstantMap({128, 128, 255}, NormalMapFormat::Rgb8);

  const Diff d = difference(flat, mapped);
  ASSERT_GT(d.covered, kSize * kSize / 4);
  EXPECT_EQ(d.nonFinite, 0);
  // Every covered pixel's normal is tilted by theta0 (this fails if 128 were decoded as 0.5).
  EXPECT_NEAR(d.sumAngle / d.covered, theta0, 0.01);
  EXPECT_NEAR(d.minAngle, theta0, 0.03);
  EXPECT_NEAR(d.maxAngle, theta0, 0.03);

  const SceneObject& obj = flatScene.objects[0];
  int checked = 0, beyond = 0;
  double worstTolerance = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 n = pixelNormal(flat.normals, x, y);
      if (n.w < 0.5f || pixelNormal(mapped.normals, x, y).w < 0.5f) continue;
      glm::vec3 origin, dir;
      pixelRay(flatScene.camera, x, y, kSize, kSize, origin, dir);
      auto hit = intersect(obj, flatScene.camera.view, origin, dir);
      if (!hit) continue;
      const glm::vec3 N = glm::normalize(glm::vec3(n));
      const glm::vec3 V = glm::normalize(-hit->positionView);
      const glm::vec3 L = lightDirection(flatScene.light, flatScene.camera.view, hit->positionView);
      const glm::vec3 base = phong(N, V, L, obj.material, flatScene.light);
      const glm::vec3 t = glm::normalize(glm::cross(N, std::abs(N.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0)));
      const glm::vec3 b = glm::cross(N, t);
      double tolerance = 0;
      for (int i = 0; i < 32; ++i) {
        const double phi = 2.0 * M_PI * i / 32.0, th = glm::radians(theta0);
        const glm::vec3 tilted = glm::normalize(float(std::cos(th)) * N +
                                                float(std::sin(th)) * (float(std::cos(phi)) * t + float(std::sin(phi)) * b));
        const glm::vec3 c = phong(tilted, V, L, obj.material, flatScene.light);
        for (int k = 0; k < 3; ++k)
          tolerance = std::max(tolerance, std::abs(srgbEncode(c[k]) - srgbEncode(base[k])));
      }
      tolerance += 1.0;
      worstTolerance = std::max(worstTolerance, tolerance);
      const glm::vec3 a = pixelRgb(flat.color, x, y), m = pixelRgb(mapped.color, x, y);
      for (int k = 0; k < 3; ++k)
        if (std::abs(a[k] - m[k]) > tolerance) ++beyond;
      ++checked;
    }
  std::printf("8-bit flat map: %d pixels, mean tilt %.4f deg (theta0 %.4f), max colour difference %.0f codes, "
              "largest per-pixel tolerance %.2f codes\n",
              checked, d.sumAngle / d.covered, theta0, d.maxCode, worstTolerance);
  EXPECT_GT(checked, kSize * kSize / 4);
  EXPECT_EQ(beyond, 0);
}

TEST_F(FlatNormalMap, NearZeroTexelsFallBackToTheGeometricNormalWithoutNaN) {
  const RenderResult flat = render(sphereScene(BumpMethod::Flat));
  // (128,128,128) decodes to (1,1,1)/255: length 0.0068, no direction to speak of.
  const RenderResult mapped = renderWithConstantMap({128, 128, 128}, NormalMapFormat::Rgb8);
  const Diff d = difference(flat, mapped);
  EXPECT_GT(d.covered, kSize * kSize / 4);
  EXPECT_EQ(d.nonFinite, 0);
  EXPECT_LE(d.maxCode, 1.0);
  EXPECT_LT(d.maxAngle, 1e-3);
}

}  // namespace
}  // namespace wrinkle::test

namespace wrinkle::test {
namespace {

// `wrinkle bake` -> `wrinkle render --normal-map`, for every format: the file written must be one
// the renderer reads (rg8 used to be a grey + alpha PNG that it refused, and that other tools
// premultiply), and each must render the relief the rgb16 bake renders, within its quantisation.
class BakedNormalMapFile : public GpuTest {};

TEST_F(BakedNormalMapFile, EveryBakeFormatRendersBackFromItsFile) {
  TempDir dir;
  const HeightDesc height{.function = HeightFunction::Bumps, .amplitude = 0.02f, .frequency = 4.0f};
  const NormalField normals = bakeNormals(*sampleHeightField(height, 128), {.strength = 128.0f});
  std::map<NormalMapFormat, RenderResult> rendered;
  for (NormalMapFormat format : {NormalMapFormat::Rgb16, NormalMapFormat::Rgb8, NormalMapFormat::Rg8}) {
    const std::filesystem::path file = dir.path() / ("map-" + std::to_string(int(format)) + ".png");
    auto written = writeNormalMaps(file, normals, 0, format, NormalConvention::OpenGl);
    ASSERT_TRUE(written) << written.error().message;
    auto onDisk =
        readImage(file, {.unassociatedAlpha = false});  // as a tool that honours alpha reads it
    ASSERT_TRUE(onDisk) << onDisk.error().message;
    EXPECT_EQ(onDisk->channels, 3) << "no alpha channel for others to premultiply";
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap};
    desc.normalMapFile = file;
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene) << scene.error().message;
    EXPECT_TRUE(scene->warnings.empty()) << scene->warnings.front();
    EXPECT_EQ(scene->objects[0].material.normalMapFormat,
              format == NormalMapFormat::Rg8 ? VK_FORMAT_R8G8_UNORM : normalMapVkFormat(format));
    rendered.emplace(format, render(*scene));
  }
  const Diff flat =
      difference(render(sphereScene(BumpMethod::Flat)), rendered.at(NormalMapFormat::Rgb16));
  for (NormalMapFormat format : {NormalMapFormat::Rgb8, NormalMapFormat::Rg8}) {
    const Diff d = difference(rendered.at(NormalMapFormat::Rgb16), rendered.at(format));
    std::printf(
        "bake format %d from its file vs rgb16: mean %.3f max %.3f deg (the relief: mean %.2f "
        "deg)\n",
        int(format), d.sumAngle / d.covered, d.maxAngle, flat.sumAngle / flat.covered);
    EXPECT_GT(d.covered, kSize * kSize / 4);
    EXPECT_EQ(d.nonFinite, 0);
    // 8-bit codes move a direction by up to atan(sqrt(2)/255) = 0.32 deg (z rebuilt: a little more
    // where steep); the relief itself tilts the normals by degrees.
    EXPECT_LT(d.sumAngle / d.covered, 0.5);
    EXPECT_GT(flat.sumAngle / flat.covered, 2.0);
  }
}

// A map whose texels are not unit normals (a colour texture given as --normal-map) is read, with a
// warning that gives the figure.
TEST_F(BakedNormalMapFile, AColourTextureAsANormalMapIsWarnedAbout) {
  auto scene = makeProceduralScene({.shape = ShapeKind::Sphere,
                                    .method = BumpMethod::NormalMap,
                                    .normalMapFile = std::filesystem::path(WRINKLE_ASSETS_DIR) /
                                                     "textures" / "crate01_color.png"});
  ASSERT_TRUE(scene) << scene.error().message;
  ASSERT_EQ(scene->warnings.size(), 1u);
  EXPECT_NE(scene->warnings[0].find("crate01_color.png"), std::string::npos) << scene->warnings[0];
  EXPECT_NE(scene->warnings[0].find("% of the texels"), std::string::npos) << scene->warnings[0];
  EXPECT_NE(scene->warnings[0].find("mean length"), std::string::npos) << scene->warnings[0];
}

}  // namespace
}  // namespace wrinkle::test
