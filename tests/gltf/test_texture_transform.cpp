// KHR_texture_transform on a normal map: the tangent frame turns and mirrors with the texture, so
// the relief keeps its shape (scene/uv_transform.h derives the frame's transform). Checked on a
// face-on plane (T = +x, B = +y, N = +z in eye space) against the derivation done here from the
// relief itself: a texel holds the normal of a height field over the image, the transform places
// that field on the surface, and the surface normal follows from the gradient of the placed field.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test.h"
#include "oracle.h"
#include "render/renderer.h"
#include "scene/height.h"
#include "scene/shapes.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 96;
constexpr double kPi = 3.14159265358979323846;

// A 2x2 plane facing +Z, normal-mapped with `map` (RGBA16) placed by `placement`, seen face-on.
Scene planeScene(const ImageData& map, const UvTransform& placement) {
  SceneObject o;
  o.name = "plane";
  o.mesh = makePlane({.width = 2.0f, .height = 2.0f, .segmentsU = 4, .segmentsV = 4}, true);
  o.material.method = BumpMethod::NormalMap;
  o.material.normalMap = std::make_shared<ImageData>(map);
  o.material.normalMapFormat = VK_FORMAT_R16G16B16A16_UNORM;
  o.material.normalUv = placement;
  Scene scene;
  scene.objects.push_back(std::move(o));
  scene.camera = orthographicCamera({0, 0, 5}, {0, 0, 0}, 1.0f, 1.0f, 1.0f, 10.0f);
  return scene;
}

RenderResult render(const Scene& scene) {
  auto r = renderOffscreen(gpu(), compiler(), scene,
                           {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : RenderResult{};
}

// The texture coordinates of mesh point (u, v), written as the extension writes its matrix
// product translation * rotation * scale (rotation as in its example: see GltfTextureTransform.
// RotationFollowsTheExtensionsExample), in double.
glm::dvec2 placed(const UvTransform& t, double u, double v) {
  const double c = std::cos(double(t.rotation)), s = std::sin(double(t.rotation));
  glm::dmat3 translation(1.0), rotation(1.0), scale(1.0);
  translation[2] = glm::dvec3(t.offset.x, t.offset.y, 1.0);
  rotation[0] = glm::dvec3(c, -s, 0.0);  // columns: u' = c u + s v, v' = -s u + c v
  rotation[1] = glm::dvec3(s, c, 0.0);
  scale[0][0] = t.scale.x;
  scale[1][1] = t.scale.y;
  const glm::dvec3 p = translation * rotation * scale * glm::dvec3(u, v, 1.0);
  return {p.x, p.y};
}

// The eye-space normal the plane must show for a constant texel `texel` placed by `t`. The texel
// is the normal of the planar relief h'(x', y') = -(n'x x' + n'y y') / n'z over the image (x' = u',
// y' = -v', the image's right and up); the plane carries h(x, y) = h'(x'(u, v), y'(u, v)) with
// x = u, y = -v, and its normal is normalize(-dh/dx, -dh/dy, 1).
glm::dvec3 expectedNormal(glm::dvec3 texel, const UvTransform& t) {
  auto h = [&](double x, double y) {
    const glm::dvec2 uv = placed(t, x, -y);
    return -(texel.x * uv.x + texel.y * -uv.y) / texel.z;
  };
  const double e = 1e-3;  // h is linear: central differences are exact up to rounding
  const double hx = (h(e, 0) - h(-e, 0)) / (2 * e), hy = (h(0, e) - h(0, -e)) / (2 * e);
  return glm::normalize(glm::dvec3(-hx, -hy, 1.0));
}

struct Comparison {
  int covered = 0;
  double meanDegrees = 0, maxDegrees = 0;
};

Comparison compare(const ImageData& normals, const std::function<glm::dvec3(int, int)>& expected) {
  Comparison c;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 n = pixelNormal(normals, x, y);
      if (n.w < 0.5f) continue;
      const double a = angleDegrees(glm::vec3(n), glm::vec3(expected(x, y)));
      c.meanDegrees += a;
      c.maxDegrees = std::max(c.maxDegrees, a);
      ++c.covered;
    }
  if (c.covered) c.meanDegrees /= c.covered;
  return c;
}

// A tilted texel, neither along an axis nor symmetric in x and y, so that a turn, a mirror and
// both are told apart; decoded as the shader decodes it (2 c / 65535 - 1).
const glm::u16vec3 kTexelCode = {
    std::uint16_t(std::lround(65535 * (0.5 + 0.5 * 0.45))),
    std::uint16_t(std::lround(65535 * (0.5 + 0.5 * 0.2))),
    std::uint16_t(std::lround(65535 * (0.5 + 0.5 * std::sqrt(1 - 0.45 * 0.45 - 0.2 * 0.2))))};

glm::dvec3 decodedTexel() {
  const glm::dvec3 n = glm::dvec3(kTexelCode) * (2.0 / 65535.0) - 1.0;
  return glm::normalize(n);
}

class TextureTransformFrame : public GpuTest {
 protected:
  // Renders the constant texel placed by `t` and compares every pixel with the derivation.
  void expectDerived(const UvTransform& t, const char* what) {
    const ImageData map = constantNormalMap(8, 8, kTexelCode, NormalMapFormat::Rgb16);
    const RenderResult r = render(planeScene(map, t));
    const glm::dvec3 expected = expectedNormal(decodedTexel(), t);
    const Comparison c = compare(r.normals, [&](int, int) { return expected; });
    const double uvOnly = angleDegrees(glm::vec3(decodedTexel()), glm::vec3(expected));
    std::printf(
        "%s: expected (%.4f, %.4f, %.4f); rendered within mean %.4f, max %.4f deg over %d "
        "pixels; turning only the UVs would be %.1f deg off\n",
        what, expected.x, expected.y, expected.z, c.meanDegrees, c.maxDegrees, c.covered, uvOnly);
    EXPECT_EQ(c.covered, kSize * kSize);
    EXPECT_LT(c.maxDegrees, 0.05);
    EXPECT_GT(uvOnly, 10.0);  // the check can tell a turned frame from an unturned one
  }
};

TEST_F(TextureTransformFrame, ConstantTiltedTexelUnderAQuarterTurn) {
  expectDerived({.offset = {0.0f, 1.0f}, .rotation = float(kPi / 2)}, "quarter turn");
}

TEST_F(TextureTransformFrame, ConstantTiltedTexelUnderAMirroringScale) {
  expectDerived({.offset = {1.0f, 0.0f}, .scale = {-1.0f, 1.0f}}, "mirror in u");
  expectDerived({.offset = {0.0f, 1.0f}, .scale = {1.0f, -1.0f}}, "mirror in v");
}

TEST_F(TextureTransformFrame, ConstantTiltedTexelUnderATurnAndAMirror) {
  expectDerived({.offset = {0.3f, 0.1f}, .rotation = 2.0f, .scale = {-1.0f, 1.0f}},
                "turn and mirror");
}

// Scale magnitudes do not change the relief's tilt (uv_transform.h says why): tiled four times,
// or stretched unevenly as gltfpack's dequantization does, the constant texel lights as it is.
TEST_F(TextureTransformFrame, ScaleMagnitudesLeaveTheTexelAsItIs) {
  const ImageData map = constantNormalMap(8, 8, kTexelCode, NormalMapFormat::Rgb16);
  for (glm::vec2 scale : {glm::vec2(4.0f, 4.0f), glm::vec2(15.5f, 15.2f), glm::vec2(3.0f, 0.5f)}) {
    const RenderResult r = render(planeScene(map, {.offset = {0.01f, 0.04f}, .scale = scale}));
    const Comparison c = compare(r.normals, [&](int, int) { return decodedTexel(); });
    EXPECT_EQ(c.covered, kSize * kSize);
    EXPECT_LT(c.maxDegrees, 0.05) << scale.x << " x " << scale.y;
  }
}

// A relief that maps onto itself under a quarter turn about the texture's centre: bumps
// h = A (cos 4 pi u' + cos 4 pi v'), whose texel centres also map onto texel centres. Turned by
// KHR_texture_transform, the plane must render as the plain one: the same normals, the same pixels.
ImageData symmetricBumps(int n) {
  ImageData img = ImageData::make(n, n, 4, PixelType::U16);
  const double slope = 0.6;  // 4 pi A
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = (i + 0.5) / n, v = (j + 0.5) / n;
      // Image frame (x' = u', y' = -v'): dh/dx' = -slope sin(4 pi u'), dh/dy' = slope sin(4 pi v').
      const glm::dvec3 normal = glm::normalize(
          glm::dvec3(slope * std::sin(4 * kPi * u), -slope * std::sin(4 * kPi * v), 1.0));
      std::uint16_t* texel =
          img.data<std::uint16_t>() + 4 * (std::size_t(j) * std::size_t(n) + std::size_t(i));
      for (int c = 0; c < 3; ++c)
        texel[c] = std::uint16_t(std::lround(65535 * (0.5 + 0.5 * normal[c])));
      texel[3] = 65535;
    }
  return img;
}

TEST_F(TextureTransformFrame, APatternThatMapsOntoItselfUnderAQuarterTurnRendersAsThePlainOne) {
  const ImageData map = symmetricBumps(64);
  const UvTransform quarter{.offset = {0.0f, 1.0f},
                            .rotation = float(kPi / 2)};  // about (0.5, 0.5)
  const RenderResult plain = render(planeScene(map, {}));
  const RenderResult turned = render(planeScene(map, quarter));
  // What engines that turn only the UVs draw: the same texels, the frame left as it was.
  Scene uvOnlyScene = planeScene(map, {});
  for (glm::vec2& uv : uvOnlyScene.objects[0].mesh.uvs) {
    const glm::dvec2 p = placed(quarter, uv.x, uv.y);
    uv = glm::vec2(p);
  }
  const RenderResult uvOnly = render(uvOnlyScene);
  auto plainAt = [&](int x, int y) { return glm::dvec3(pixelNormal(plain.normals, x, y)); };
  const Comparison c = compare(turned.normals, plainAt);
  const Comparison naive = compare(uvOnly.normals, plainAt);
  int maxCode = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec3 a = pixelRgb(plain.color, x, y), b = pixelRgb(turned.color, x, y);
      for (int k = 0; k < 3; ++k)
        maxCode = std::max(maxCode, int(std::lround(std::abs(a[k] - b[k]))));
    }
  std::printf(
      "quarter-turned symmetric bumps against plain: mean %.5f, max %.5f deg, max colour "
      "difference %d codes; turning only the UVs: mean %.2f, max %.2f deg\n",
      c.meanDegrees, c.maxDegrees, maxCode, naive.meanDegrees, naive.maxDegrees);
  EXPECT_EQ(c.covered, kSize * kSize);
  EXPECT_LT(c.maxDegrees, 0.05);
  EXPECT_LE(maxCode, 1);
  EXPECT_GT(naive.meanDegrees, 5.0);  // the comparison can fail
}

// The base colour texture is placed by its own transform: a 2x2 texture (red, green / blue, white)
// sampled nearest, scaled by a half about the top-right texel's corner, shows only that texel
// (green); turned a quarter about the texture's centre, the plane's top-left quadrant shows the
// texel the turn brings there.
TEST_F(TextureTransformFrame, BaseColourTextureIsPlacedByItsTransform) {
  ImageData colours = ImageData::make(2, 2, 4, PixelType::U8);
  const std::uint8_t texels[16] = {255, 0, 0,   255, 0,   255, 0,   255,
                                   0,   0, 255, 255, 255, 255, 255, 255};
  std::memcpy(colours.data<std::uint8_t>(), texels, sizeof texels);
  auto centreColour = [&](const UvTransform& t, int px, int py) {
    Scene scene =
        planeScene(constantNormalMap(2, 2, {32768, 32768, 65535}, NormalMapFormat::Rgb16), {});
    Material& m = scene.objects[0].material;
    m.method = BumpMethod::Flat;
    m.normalMap.reset();
    m.baseColor = glm::vec3(1.0f);
    m.ka = 1.0f, m.kd = 0.0f, m.ks = 0.0f;  // ambient only: the texture's colour as it is
    m.baseColorTexture = std::make_shared<ImageData>(colours);
    m.baseColorSampler = {.magFilter = VK_FILTER_NEAREST,
                          .minFilter = VK_FILTER_NEAREST,
                          .mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST};
    m.baseColorUv = t;
    const RenderResult r = render(scene);
    return pixelRgb(r.color, px, py);
  };
  auto dominant = [](glm::vec3 c) {
    return c.r > 128 && c.g > 128 && c.b > 128 ? 3 : c.r > c.g && c.r > c.b ? 0 : c.g > c.b ? 1 : 2;
  };
  // Plain: the top-left quadrant of the plane is the top-left texel (red).
  EXPECT_EQ(dominant(centreColour({}, kSize / 4, kSize / 4)), 0);
  // u' = 0.5 + 0.5 u, v' = 0.5 v: the whole plane on the top-right texel (green).
  const UvTransform half{.offset = {0.5f, 0.0f}, .scale = {0.5f, 0.5f}};
  EXPECT_EQ(dominant(centreColour(half, kSize / 4, kSize / 4)), 1);
  EXPECT_EQ(dominant(centreColour(half, 3 * kSize / 4, 3 * kSize / 4)), 1);
  // A quarter turn about the centre: (u, v) -> (v, 1 - u); the top-left quadrant (u, v < 0.5)
  // reads u' < 0.5, v' > 0.5: the bottom-left texel (blue).
  const UvTransform quarter{.offset = {0.0f, 1.0f}, .rotation = float(kPi / 2)};
  EXPECT_EQ(dominant(centreColour(quarter, kSize / 4, kSize / 4)), 2);
}

}  // namespace
}  // namespace wrinkle::test
