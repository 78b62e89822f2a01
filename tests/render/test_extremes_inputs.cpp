// The extremes suite, inputs: normal-map texels with no direction or off the unit sphere,
// degenerate UVs, Phong's exponent at 0 and 1e4, texture sizes (docs/extremes.md).
#include <glm/gtc/matrix_transform.hpp>

#include "extremes.h"
#include "geometry/tangents.h"
#include "scene/procedural_scene.h"
#include "scene/shapes.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 64;

// The 2 x 2 plane facing the camera straight on: eye space is world space moved back 3 units, so
// the tangent frame is (X, Y, Z) in eye space too.
Scene facingPlane(BumpMethod method, ShadingPrecision precision) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = method, .precision = precision};
  desc.normalMapSize = 4;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  scene->camera = perspectiveCamera({0.0f, 0.0f, 3.0f}, {0, 0, 0}, 40.0f, 1.0f);
  return std::move(*scene);
}

// Texels with no direction ((128,128,128) decodes to length 0.0068; (127,127,127) and
// (128,128,129) likewise), off the unit sphere ((255,255,255), (0,0,0): length sqrt 3, the latter
// into the surface), in the surface's plane ((255,128,128): N.V = 0) and facing into the surface.
constexpr std::uint8_t kTexels[16][3] = {
    {128, 128, 128}, {127, 127, 127}, {128, 128, 129}, {128, 128, 255},
    {255, 255, 255}, {0, 0, 0},       {255, 128, 128}, {128, 0, 128},
    {128, 128, 0},   {255, 0, 255},   {0, 255, 0},     {64, 200, 90},
    {129, 127, 128}, {200, 200, 200}, {10, 250, 250},  {128, 128, 131}};

ImageData texelMap() {
  ImageData img = ImageData::make(4, 4, 4, PixelType::U8);
  for (int i = 0; i < 16; ++i)
    for (int c = 0; c < 4; ++c) img.data<std::uint8_t>()[i * 4 + c] = c < 3 ? kTexels[i][c] : 255;
  return img;
}

// What the texel means (glTF's decode, normal_decode.glsl's guard): its direction, or the surface's
// own normal where the decoded vector is shorter than 0.03.
glm::vec3 expectedFromTexel(int i) {
  const glm::vec3 v = 2.0f * glm::vec3(kTexels[i][0], kTexels[i][1], kTexels[i][2]) / 255.0f - 1.0f;
  return glm::length(v) < 0.03f ? glm::vec3(0, 0, 1) : glm::normalize(v);
}

// Nearest sampling of a 4 x 4 map magnified over the plane: every pixel away from a texel border
// shows one texel's normal exactly. Bound: 0.05 deg in fp32 (the frame from derivatives is
// (X, Y, Z) to float rounding), 0.2 deg in fp16 (unit vector to 2^-11 per component).
TEST_F(GpuTest, ExtremesNormalMapTexelsWithoutDirection) {
  for (BumpMethod method : {BumpMethod::NormalMap, BumpMethod::NormalMapCotangent})
    for (ShadingPrecision precision : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
      Scene scene = facingPlane(method, precision);
      Material& m = scene.objects[0].material;
      m.normalMap = std::make_shared<ImageData>(texelMap());
      m.normalMapFormat = VK_FORMAT_R8G8B8A8_UNORM;
      m.bumpSampling = TextureSampling::Nearest;
      const RenderResult r = renderAov(scene, kSize);
      const std::string what =
          std::string(bumpMethodName(method)) + " " + shadingPrecisionName(precision);
      expectSound(r, what);
      double worst = 0;
      int compared = 0;
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          glm::vec3 origin, dir;
          pixelRay(scene.camera, x, y, kSize, kSize, origin, dir);
          const auto hit = intersect(scene.objects[0], scene.camera.view, origin, dir);
          if (!hit) continue;
          const glm::vec2 t = hit->uv * 4.0f;
          const glm::vec2 f = glm::fract(t);
          if (std::min({f.x, f.y, 1.0f - f.x, 1.0f - f.y}) < 0.1f) continue;  // texel borders
          const int i = int(t.y) * 4 + int(t.x);
          worst = std::max(
              worst, angleDegrees(glm::vec3(pixelNormal(r.normals, x, y)), expectedFromTexel(i)));
          ++compared;
        }
      std::printf("normal-map texels, %s: %d pixels, worst %.4f deg\n", what.c_str(), compared,
                  worst);
      EXPECT_GT(compared, 1000);
      EXPECT_LT(worst, precision == ShadingPrecision::Fp32 ? 0.05 : 0.2) << what;
    }
}

// The plane with its UVs replaced: all equal, collinear (u = v), one triangle of zero area. The
// derivative methods then have no frame (or a rank-1 one) and the vertex tangents come from the
// MikkTSpace generator's fallback. Where the frame vanishes the normal is the surface's (within
// 0.01 deg); every other frame is orthonormal around N, so the angle to N is the texel's own tilt
// at most; the rank-1 cotangent frame: sound only.
TEST_F(GpuTest, ExtremesDegenerateUvs) {
  const std::vector<glm::vec2> layouts[] = {
      {{0.3f, 0.3f}, {0.3f, 0.3f}, {0.3f, 0.3f}, {0.3f, 0.3f}},
      {{0.1f, 0.1f}, {0.9f, 0.9f}, {0.4f, 0.4f}, {0.6f, 0.6f}},
      {{0.2f, 0.2f}, {0.2f, 0.2f}, {0.2f, 0.2f}, {1.0f, 1.0f}}};
  const char* names[] = {"equal", "collinear", "zero-area"};
  for (int l = 0; l < 3; ++l)
    for (BumpMethod method :
         {BumpMethod::NormalMap, BumpMethod::NormalMapCotangent, BumpMethod::SurfaceGradient})
      for (ShadingPrecision precision : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
        Scene scene = facingPlane(method, precision);
        MeshData& mesh = scene.objects[0].mesh;
        ASSERT_EQ(mesh.vertexCount(), 4u);
        mesh.uvs = layouts[l];
        if (!mesh.tangents.empty()) {
          mesh.tangents.clear();
          mesh = generateTangents(mesh);
        }
        const RenderResult r = renderAov(scene, kSize);
        const std::string what = std::string(names[l]) + " uvs, " + bumpMethodName(method) + " " +
                                 shadingPrecisionName(precision);
        expectSound(r, what);
        const double worst = worstAngleTo(r, glm::vec3(0, 0, 1));
        std::printf("%s: worst %.4f deg off the surface normal\n", what.c_str(), worst);
        if (l == 0 && method != BumpMethod::NormalMap) {
          EXPECT_LT(worst, 0.01) << what;
        }
        if (method ==
            BumpMethod::NormalMap) {  // an orthonormal frame around N: the texel's tilt at most
          const ImageData& map = *scene.objects[0].material.normalMap;
          double tilt = 0;
          for (int ty = 0; ty < map.height; ++ty)
            for (int tx = 0; tx < map.width; ++tx)
              tilt =
                  std::max(tilt, angleDegrees(2.0f * glm::vec3(map.at(tx, ty, 0), map.at(tx, ty, 1),
                                                               map.at(tx, ty, 2)) -
                                                  1.0f,
                                              {0, 0, 1}));
          EXPECT_LT(worst, tilt + 0.05) << what;
        }
      }
}

// Phong's exponent: s = 0 lights every lit pixel with ks (x^0 = 1, also at x = 0, where GLSL's
// pow(0, 0) is undefined), s = 1e4 a pinpoint highlight (the base is clamped to [0, 1]). Against
// the CPU oracle's Phong (oracle.h, std::pow(0, 0) = 1) at every covered pixel away from edges:
// within 2 codes in fp32 (as the oracle test), 4 in fp16 (10 bits of mantissa through Phong).
// Blinn-Phong at s = 0 is the same image as Phong at s = 0.
TEST_F(GpuTest, ExtremesPhongShininess) {
  for (float shininess : {0.0f, 1e4f})
    for (ShadingPrecision precision : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
      ProceduralSceneDesc desc{
          .shape = ShapeKind::Sphere, .method = BumpMethod::Flat, .precision = precision};
      desc.sphere = {.radius = 1.0f, .segmentsU = 48, .segmentsV = 24};
      auto scene = makeProceduralScene(desc);
      ASSERT_TRUE(scene);
      Material& m = scene->objects[0].material;
      m.shininess = shininess;
      const RenderResult r = renderAov(*scene, kSize);
      expectSound(r, "shininess");
      double worst = 0;
      int compared = 0;
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          glm::vec3 origin, dir;
          pixelRay(scene->camera, x, y, kSize, kSize, origin, dir);
          const auto hit = intersect(scene->objects[0], scene->camera.view, origin, dir);
          if (!hit || hit->minBarycentric < 0.02f) continue;
          const glm::vec3 N = glm::normalize(hit->normalView),
                          V = glm::normalize(-hit->positionView);
          const glm::vec3 L = lightDirection(scene->light, scene->camera.view, hit->positionView);
          const glm::vec3 lin = phong(N, V, L, m, scene->light);
          const glm::vec3 got = pixelRgb(r.color, x, y);
          for (int k = 0; k < 3; ++k)
            worst = std::max(worst, std::abs(double(got[k]) - srgbEncode(lin[k])));
          ++compared;
        }
      std::printf("shininess %g, %s: %d pixels, worst %.2f codes off the CPU's Phong\n", shininess,
                  shadingPrecisionName(precision), compared, worst);
      EXPECT_GT(compared, 500);
      EXPECT_LE(worst, precision == ShadingPrecision::Fp32 ? 2.0 : 4.0);
      if (shininess == 0.0f) {
        m.blinnPhong = true;
        const RenderResult blinn = renderAov(*scene, kSize);
        EXPECT_EQ(blinn.color.pixels, r.color.pixels) << "Blinn-Phong at s = 0";
      }
    }
}

// Texture sizes: 1 x 1, non-power-of-two (3 x 5: odd mip chains), the device's largest side
// (maxImageDimension2D x 1), 8- and 16-bit. A constant texel makes the answer known at any mip and
// filter: the normal maps show its direction (0.05 deg, fp32 rounding, where magnified; 0.78 deg
// where read from mips), the 16-bit height maps
// (blinn-height, surface-gradient) the flat normal (a constant has no slope: 0.01 deg).
ImageData constantMap(int w, int h, int channels, PixelType type, float value) {
  ImageData img = ImageData::make(w, h, channels, type);
  const std::size_t n = std::size_t(w) * h * channels;
  for (std::size_t k = 0; k < n; ++k) {
    const float v = channels >= 3 ? glm::vec3(0.70f, 0.45f, 0.90f)[int(k % channels) % 3] : value;
    if (type == PixelType::U8) img.data<std::uint8_t>()[k] = std::uint8_t(std::lround(255.0f * v));
    if (type == PixelType::U16)
      img.data<std::uint16_t>()[k] = std::uint16_t(std::lround(65535.0f * v));
    if (channels == 4 && k % 4 == 3) img.data<std::uint8_t>()[k] = 255;
  }
  return img;
}

TEST_F(GpuTest, ExtremesTextureSizes) {
  const int largest = int(gpu().properties().limits.maxImageDimension2D);
  const std::pair<int, int> sizes[] = {{1, 1}, {3, 5}, {largest, 1}, {1, largest}};
  // The texel as stored, decoded.
  const ImageData probe = constantMap(1, 1, 4, PixelType::U8, 0);
  const glm::vec3 texel = glm::normalize(
      2.0f * glm::vec3(probe.at(0, 0, 0), probe.at(0, 0, 1), probe.at(0, 0, 2)) - 1.0f);
  for (const auto& [w, h] : sizes) {
    for (BumpMethod method : {BumpMethod::NormalMap, BumpMethod::NormalMapCotangent}) {
      Scene scene = facingPlane(method, ShadingPrecision::Fp32);
      scene.objects[0].material.normalMap =
          std::make_shared<ImageData>(constantMap(w, h, 4, PixelType::U8, 0));
      const RenderResult r = renderAov(scene, kSize);
      const std::string what =
          std::to_string(w) + "x" + std::to_string(h) + " " + bumpMethodName(method);
      expectSound(r, what);
      const double worst = worstAngleTo(r, texel);
      std::printf("%s: worst %.4f deg off the texel's normal\n", what.c_str(), worst);
      // Minified (the largest side over 64 pixels) the map is read from mip levels, each re-encoded
      // to 8 bits after renormalizing: its own 8-bit bound, 0.78 deg.
      EXPECT_LT(worst, std::max(w, h) > kSize ? 0.78 : 0.05) << what;
    }
    for (BumpMethod method : {BumpMethod::BlinnHeight, BumpMethod::SurfaceGradient}) {
      Scene scene = facingPlane(method, ShadingPrecision::Fp32);
      scene.objects[0].material.heightMap =
          std::make_shared<ImageData>(constantMap(w, h, 1, PixelType::U16, 0.6f));
      const RenderResult r = renderAov(scene, kSize);
      const std::string what =
          std::to_string(w) + "x" + std::to_string(h) + " 16-bit " + bumpMethodName(method);
      expectSound(r, what);
      const double worst = worstAngleTo(r, glm::vec3(0, 0, 1));
      std::printf("%s: worst %.4f deg off flat\n", what.c_str(), worst);
      EXPECT_LT(worst, 0.01) << what;
    }
  }
}

// 16-bit and float height maps: a ramp along u, t = k (x + 1/2) / w at texel x (float: k = 500,
// far outside UNORM's range, shown at heightScale 1/1000), clamped at the edges. Bilinear
// filtering and one-texel differences are exact on a linear ramp, so away from the edges both
// methods show the plane tilted by atan(k' / 2) (k' the slope in phi per u, the plane 2 wide):
// within 0.05 deg (16-bit: codes of 1/65535 move the slope by 1e-4 of itself).
TEST_F(GpuTest, ExtremesHeightMapPrecisions) {
  constexpr int w = 64;
  for (PixelType type : {PixelType::U16, PixelType::F32}) {
    const float k = type == PixelType::F32 ? 500.0f : 0.5f;
    const float scale = type == PixelType::F32 ? 1e-3f : 1.0f;
    ImageData ramp = ImageData::make(w, 4, 1, type);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < w; ++x) {
        const float t = k * (float(x) + 0.5f) / float(w);
        if (type == PixelType::F32) ramp.data<float>()[y * w + x] = t;
        else ramp.data<std::uint16_t>()[y * w + x] = std::uint16_t(std::lround(65535.0f * t));
      }
    const float slope = k * scale;  // phi per unit u
    const glm::vec3 expected = glm::normalize(glm::vec3(-slope / 2.0f, 0.0f, 1.0f));
    for (BumpMethod method : {BumpMethod::BlinnHeight, BumpMethod::SurfaceGradient}) {
      Scene scene = facingPlane(method, ShadingPrecision::Fp32);
      Material& m = scene.objects[0].material;
      m.heightMap = std::make_shared<ImageData>(ramp);
      m.heightScale = scale;
      m.heightOffset = 0.0f;
      m.normalSampler.addressU = m.normalSampler.addressV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
      const RenderResult r = renderAov(scene, kSize);
      const std::string what = std::string(pixelTypeName(type)) + " ramp, " + bumpMethodName(method);
      expectSound(r, what);
      double worst = 0;
      int compared = 0;
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          glm::vec3 origin, dir;
          pixelRay(scene.camera, x, y, kSize, kSize, origin, dir);
          const auto hit = intersect(scene.objects[0], scene.camera.view, origin, dir);
          if (!hit || hit->uv.x < 0.1f || hit->uv.x > 0.9f) continue;
          worst = std::max(worst, angleDegrees(glm::vec3(pixelNormal(r.normals, x, y)), expected));
          ++compared;
        }
      std::printf("%s: %d pixels, worst %.4f deg off the ramp's tilt (%.1f deg)\n", what.c_str(), compared, worst,
                  angleDegrees(expected, {0, 0, 1}));
      EXPECT_GT(compared, 1000);
      EXPECT_LT(worst, 0.05) << what;
    }
  }
}

}  // namespace
}  // namespace wrinkle::test
