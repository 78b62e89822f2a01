// A height written as a GLSL function in a file (HeightFunction::Shader, the playground's) goes
// through the engine's own shaders: the built-in sines written as such a file give the built-in
// sines' normals (its derivatives by the 6th-order differences of height_shader.glsl), the GPU
// bake of its normal map is the CPU bake of the built-in one, and a cached pipeline follows the
// file's content.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "gpu_test.h"
#include "oracle.h"
#include "render/height_bake.h"
#include "render/render_cache.h"
#include "render/renderer.h"
#include "scene/procedural_scene.h"
#include "temp_dir.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 128;

std::filesystem::path writeFile(const TempDir& dir, const std::string& name,
                                const std::string& text) {
  const auto path = dir.path() / name;
  std::ofstream(path) << text;
  return path;
}

// heights.glsl's own sines, as a user would write them with the engine's include.
std::string sinesFile(float amplitude, float frequency) {
  return "#include \"heights.glsl\"\nfloat height(vec2 uv) { return heightSines(uv, " +
         std::to_string(amplitude) + ", " + std::to_string(frequency) + ").x; }\n";
}

RenderResult render(const ProceduralSceneDesc& desc, RenderCache* cache = nullptr) {
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  auto r = renderOffscreen(gpu(), compiler(), *scene,
                           {.width = kSize, .height = kSize, .normalAov = true, .cache = cache});
  EXPECT_TRUE(r) << r.error().message;
  return std::move(*r);
}

double maxAngle(const ImageData& a, const ImageData& b) {
  double worst = 0;
  int covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 na = pixelNormal(a, x, y), nb = pixelNormal(b, x, y);
      EXPECT_EQ(na.w, nb.w) << "coverage differs at " << x << "," << y;
      if (na.w < 0.5f) continue;
      ++covered;
      worst = std::max(worst, angleDegrees(glm::vec3(na), glm::vec3(nb)));
    }
  EXPECT_GT(covered, kSize * kSize / 4);
  return worst;
}

class ShaderHeight : public GpuTest {};

TEST_F(ShaderHeight, TheBuiltInSinesAsAFileGiveTheirNormals) {
  TempDir dir;
  const HeightDesc builtIn{
      .function = HeightFunction::Sines, .amplitude = 0.02f, .frequency = 4.0f};
  HeightDesc shader{.function = HeightFunction::Shader,
                    .shaderFile = writeFile(dir, "sines.glsl", sinesFile(0.02f, 4.0f))};
  for (BumpMethod method : {BumpMethod::Exact, BumpMethod::BlinnAnalytic, BumpMethod::BlinnHeight,
                            BumpMethod::Displaced}) {
    // blinn-height's built-in reads a height texture; the file's reads the function itself
    // (central differences, step 2^-12): it is compared with the built-in Blinn of the exact
    // derivatives, blinn-analytic.
    const BumpMethod builtInMethod =
        method == BumpMethod::BlinnHeight ? BumpMethod::BlinnAnalytic : method;
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = builtInMethod, .height = builtIn};
    desc.displacement = Displacement::Tessellation;
    desc.displacedSegments = 64;
    const RenderResult expected = render(desc);
    desc.method = method;
    desc.height = shader;
    const RenderResult got = render(desc);
    const double bound = method == BumpMethod::BlinnHeight ? 0.01 : 0.002;
    const double angle = maxAngle(got.normals, expected.normals);
    EXPECT_LT(angle, bound) << bumpMethodName(method);
    std::printf("%s: the file's height against the built-in: max %.2e deg\n", bumpMethodName(method), angle);
  }
}

TEST_F(ShaderHeight, TheGpuBakeIsTheCpuBake) {
  TempDir dir;
  const HeightDesc builtIn{
      .function = HeightFunction::Sines, .amplitude = 0.02f, .frequency = 4.0f};
  const HeightDesc shader{.function = HeightFunction::Shader,
                          .shaderFile = writeFile(dir, "sines.glsl", sinesFile(0.02f, 4.0f))};
  const glm::vec2 unit = textureUnitSize({.shape = ShapeKind::Sphere});
  for (NormalMapFormat format :
       {NormalMapFormat::Rgb8, NormalMapFormat::Rg8, NormalMapFormat::Rgb16}) {
    auto gpuMap = bakeShaderHeightNormalMap(gpu(), compiler(), shader, 64, unit, format,
                                            std::chrono::seconds(60));
    ASSERT_TRUE(gpuMap) << gpuMap.error().message;
    const ImageData cpuMap = bakeNormalMap(builtIn, 64, 64, unit.x, unit.y, format);
    ASSERT_EQ(gpuMap->byteSize(), cpuMap.byteSize());
    ASSERT_EQ(gpuMap->type, cpuMap.type);
    int worst = 0;
    const std::size_t values = cpuMap.byteSize() / (cpuMap.type == PixelType::U16 ? 2 : 1);
    for (std::size_t i = 0; i < values; ++i) {
      const int a = cpuMap.type == PixelType::U16 ? gpuMap->data<std::uint16_t>()[i]
                                                  : gpuMap->data<std::uint8_t>()[i];
      const int b = cpuMap.type == PixelType::U16 ? cpuMap.data<std::uint16_t>()[i]
                                                  : cpuMap.data<std::uint8_t>()[i];
      worst = std::max(worst, std::abs(a - b));
    }
    // One code: the two round the same normal to within fp32 (16-bit codes: 2^-16 of a unit).
    EXPECT_LE(worst, format == NormalMapFormat::Rgb16 ? 4 : 1) << normalMapFormatName(format);
  }
}

TEST_F(ShaderHeight, ACachedPipelineFollowsTheFile) {
  TempDir dir;
  const auto file = writeFile(dir, "h.glsl", sinesFile(0.02f, 4.0f));
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = BumpMethod::BlinnAnalytic};
  desc.height = {.function = HeightFunction::Shader, .shaderFile = file};
  RenderCache cache;
  const RenderResult first = render(desc, &cache);
  writeFile(dir, "h.glsl", sinesFile(0.02f, 7.0f));
  const RenderResult second = render(desc, &cache);
  EXPECT_GT(maxAngle(first.normals, second.normals), 1.0) << "the old file's pipeline was reused";
}

TEST_F(ShaderHeight, ErrorsNameTheUsersFileAndLine) {
  TempDir dir;
  const auto file = writeFile(dir, "broken.glsl", "float height(vec2 uv) {\n  return uv.z;\n}\n");
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = BumpMethod::BlinnHeight};
  desc.height = {.function = HeightFunction::Shader, .shaderFile = file};
  auto scene = makeProceduralScene(desc);
  ASSERT_TRUE(scene) << scene.error().message;
  Status s = compileSceneShaders(compiler(), *scene, false);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(file.lexically_normal().generic_string() + ":2:"),
            std::string::npos)
      << s.error().message;
}

TEST_F(ShaderHeight, TheCpuCannotDisplaceOrBakeIt) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = BumpMethod::Displaced};
  desc.height = {.function = HeightFunction::Shader, .shaderFile = "h.glsl"};
  EXPECT_FALSE(makeProceduralScene(desc));  // --displacement mesh
  desc.method = BumpMethod::NormalMap;
  EXPECT_FALSE(makeProceduralScene(desc));  // no GPU-baked map given
}

}  // namespace
}  // namespace wrinkle::test
