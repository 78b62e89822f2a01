// "Model only what a scene requires": the material decides the vertex streams and the shader
// variant; and double-sided materials light back faces from their own side.
#include <algorithm>

#include "gpu_test.h"
#include "oracle.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"

namespace wrinkle::test {
namespace {

// SPIR-V opcodes (SPIR-V specification, section 3.49): an image sample or sampled-image type
// exists only where a texture is read.
constexpr std::uint32_t kOpTypeSampledImage = 27;
constexpr std::uint32_t kOpImageSampleImplicitLod = 87;
constexpr std::uint32_t kOpImageSampleExplicitLod = 88;
constexpr std::uint32_t kOpImageGather = 96;
constexpr std::uint32_t kOpCapability = 17;
constexpr std::uint32_t kCapabilityFloat16 = 9;
constexpr std::uint32_t kOpVariable = 59;
constexpr std::uint32_t kStorageClassOutput = 3;

// Instructions with `opcode` whose operand word `operand` (1 = the first after the opcode word)
// equals `value`.
int countInstructions(const std::vector<std::uint32_t>& spirv, std::uint32_t opcode, std::size_t operand,
                      std::uint32_t value) {
  int n = 0;
  for (std::size_t i = 5; i < spirv.size();) {
    const std::uint32_t words = std::max<std::uint32_t>(spirv[i] >> 16, 1);
    if ((spirv[i] & 0xffff) == opcode && operand < words && spirv[i + operand] == value) ++n;
    i += words;
  }
  return n;
}

bool hasOpcode(const std::vector<std::uint32_t>& spirv, std::uint32_t opcode) {
  for (std::size_t i = 5; i < spirv.size();) {
    const std::uint32_t words = spirv[i] >> 16;
    if ((spirv[i] & 0xffff) == opcode) return true;
    i += std::max<std::uint32_t>(words, 1);
  }
  return false;
}

bool hasDefine(const DrawInfo& d, const std::string& name) {
  return std::any_of(d.defines.begin(), d.defines.end(), [&](const ShaderDefine& x) { return x.name == name; });
}
bool hasStream(const DrawInfo& d, std::uint32_t location) {
  return std::any_of(d.vertexStreams.begin(), d.vertexStreams.end(),
                     [&](const VertexStream& s) { return s.location == location; });
}

class Requirements : public GpuTest {};

// Every method of the ladder: its variant holds its own code and streams, nothing else.
TEST_F(Requirements, EachMethodsVariantHoldsOnlyItsOwnCode) {
  struct Expect {
    BumpMethod method;
    bool samples, tangents, uvs;
    const char* define;  // the method's own define, or nullptr
  };
  const Expect cases[] = {
      {BumpMethod::Flat, false, false, false, nullptr},
      {BumpMethod::Displaced, false, false, false, nullptr},
      {BumpMethod::BlinnAnalytic, false, false, true, "WRINKLE_METHOD_BLINN_ANALYTIC"},
      {BumpMethod::Exact, false, false, true, "WRINKLE_METHOD_EXACT"},
      {BumpMethod::BlinnHeight, true, false, true, "WRINKLE_METHOD_BLINN_HEIGHT"},
      {BumpMethod::NormalMap, true, true, true, "WRINKLE_METHOD_NORMAL_MAP"},
      {BumpMethod::NormalMapCotangent, true, false, true, "WRINKLE_METHOD_NORMAL_MAP_COTANGENT"},
      {BumpMethod::SurfaceGradient, true, false, true, "WRINKLE_METHOD_SURFACE_GRADIENT"},
  };
  const char* methodDefines[] = {"WRINKLE_METHOD_BLINN_ANALYTIC", "WRINKLE_METHOD_EXACT", "WRINKLE_METHOD_BLINN_HEIGHT",
                                 "WRINKLE_METHOD_NORMAL_MAP", "WRINKLE_METHOD_NORMAL_MAP_COTANGENT",
                                 "WRINKLE_METHOD_SURFACE_GRADIENT"};
  for (const Expect& e : cases) {
    auto scene = makeProceduralScene({.shape = ShapeKind::Sphere, .method = e.method, .normalMapSize = 16,
                                      .displacedSegments = 16});
    ASSERT_TRUE(scene) << scene.error().message;
    auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 32, .height = 32});
    ASSERT_TRUE(r) << bumpMethodName(e.method) << ": " << r.error().message;
    const DrawInfo& d = r->draws.at(0);
    const char* name = bumpMethodName(e.method);
    EXPECT_EQ(hasStream(d, 3), e.tangents) << name;
    EXPECT_EQ(hasStream(d, 2), e.uvs) << name;
    for (const char* def : methodDefines)
      EXPECT_EQ(hasDefine(d, def), e.define && std::string(def) == e.define) << name << " " << def;
    auto fs = compiler().compileFile(defaultShaderDir() / "forward.frag", ShaderStage::Fragment, d.defines);
    ASSERT_TRUE(fs) << fs.error().message;
    EXPECT_EQ(hasOpcode(fs->spirv, kOpTypeSampledImage), e.samples) << name;
  }
}

TEST_F(Requirements, FlatSceneBuildsNoTangentStreamAndNoNormalMapCode) {
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::NormalMap}) {
    auto scene = makeProceduralScene({.shape = ShapeKind::Sphere, .method = method, .normalMapSize = 16});
    ASSERT_TRUE(scene);
    const bool wantsMap = method == BumpMethod::NormalMap;
    EXPECT_EQ(scene->objects[0].mesh.tangents.empty(), !wantsMap) << "tangents generated for nothing";
    auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 32, .height = 32});
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->draws.size(), 1u);
    const DrawInfo& d = r->draws[0];
    EXPECT_EQ(hasStream(d, 3), wantsMap) << bumpMethodName(method);  // tangent location
    EXPECT_EQ(hasStream(d, 2), wantsMap) << bumpMethodName(method);  // UVs
    EXPECT_EQ(hasDefine(d, "WRINKLE_METHOD_NORMAL_MAP"), wantsMap);
    EXPECT_EQ(hasDefine(d, "WRINKLE_TANGENTS"), wantsMap);
    // The compiled variant itself: no texture access at all in the flat one.
    auto fs = compiler().compileFile(defaultShaderDir() / "forward.frag", ShaderStage::Fragment, d.defines);
    ASSERT_TRUE(fs) << fs.error().message;
    EXPECT_EQ(hasOpcode(fs->spirv, kOpTypeSampledImage), wantsMap) << bumpMethodName(method);
    EXPECT_EQ(hasOpcode(fs->spirv, kOpImageSampleImplicitLod), wantsMap) << bumpMethodName(method);
  }
}

// The options of a method reach its variant only where the method has them, and change the code as
// they claim: a two-channel map's decode, explicit-LOD sampling, one gather, float16 arithmetic, and
// the normal AOV's second output only when it is asked for.
TEST_F(Requirements, MethodOptionsReachOnlyTheVariantsThatUseThem) {
  struct Expect {
    const char* what;
    ProceduralSceneDesc desc;
    bool aov;
    std::vector<const char*> defines, absent;
    bool implicitLod, explicitLod, gather, float16;
    int outputs;
  };
  const ProceduralSceneDesc sphere{.shape = ShapeKind::Sphere, .normalMapSize = 16};
  auto with = [&](BumpMethod m, auto change) {
    ProceduralSceneDesc d = sphere;
    d.method = m;
    change(d);
    return d;
  };
  auto none = [](ProceduralSceneDesc&) {};
  const std::vector<Expect> cases = {
      // Flat has no bump texture: sampling and format do not apply.
      {"flat, level0, rg8", with(BumpMethod::Flat, [](auto& d) {
         d.bumpSampling = TextureSampling::Level0;
         d.normalMapFormat = NormalMapFormat::Rg8;
       }), false, {}, {"WRINKLE_SAMPLE_LEVEL0", "WRINKLE_NORMAL_MAP_RG", "WRINKLE_FP16", "WRINKLE_NORMAL_AOV"},
       false, false, false, false, 1},
      {"flat with the AOV", with(BumpMethod::Flat, none), true, {"WRINKLE_NORMAL_AOV"}, {}, false, false, false, false, 2},
      {"normal-map rgb8", with(BumpMethod::NormalMap, none), false, {}, {"WRINKLE_NORMAL_MAP_RG", "WRINKLE_SAMPLE_LEVEL0"},
       true, false, false, false, 1},
      {"normal-map rg8 level0", with(BumpMethod::NormalMap, [](auto& d) {
         d.normalMapFormat = NormalMapFormat::Rg8;
         d.bumpSampling = TextureSampling::Level0;
       }), false, {"WRINKLE_NORMAL_MAP_RG", "WRINKLE_SAMPLE_LEVEL0"}, {}, false, true, false, false, 1},
      {"normal-map fp16", with(BumpMethod::NormalMap, [](auto& d) { d.precision = ShadingPrecision::Fp16; }), false,
       {"WRINKLE_FP16"}, {}, true, false, false, true, 1},
      {"blinn-height gather", with(BumpMethod::BlinnHeight, [](auto& d) { d.heightFilter = HeightFilter::Gather; }),
       false, {}, {"WRINKLE_SAMPLE_LEVEL0"}, false, false, true, false, 1},
      {"blinn-height central nearest", with(BumpMethod::BlinnHeight, [](auto& d) {
         d.bumpSampling = TextureSampling::Nearest;
       }), false, {"WRINKLE_SAMPLE_LEVEL0"}, {}, false, true, false, false, 1},
      {"blinn-analytic fp16", with(BumpMethod::BlinnAnalytic, [](auto& d) { d.precision = ShadingPrecision::Fp16; }),
       false, {"WRINKLE_FP16"}, {"WRINKLE_SAMPLE_LEVEL0"}, false, false, false, true, 1},
  };
  for (const Expect& e : cases) {
    auto scene = makeProceduralScene(e.desc);
    ASSERT_TRUE(scene) << e.what << ": " << scene.error().message;
    auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 32, .height = 32, .normalAov = e.aov});
    ASSERT_TRUE(r) << e.what << ": " << r.error().message;
    const DrawInfo& d = r->draws.at(0);
    for (const char* def : e.defines) EXPECT_TRUE(hasDefine(d, def)) << e.what << " lacks " << def;
    for (const char* def : e.absent) EXPECT_FALSE(hasDefine(d, def)) << e.what << " has " << def;
    auto fs = compiler().compileFile(defaultShaderDir() / "forward.frag", ShaderStage::Fragment, d.defines);
    ASSERT_TRUE(fs) << e.what << ": " << fs.error().message;
    EXPECT_EQ(hasOpcode(fs->spirv, kOpImageSampleImplicitLod), e.implicitLod) << e.what;
    EXPECT_EQ(hasOpcode(fs->spirv, kOpImageSampleExplicitLod), e.explicitLod) << e.what;
    EXPECT_EQ(hasOpcode(fs->spirv, kOpImageGather), e.gather) << e.what;
    EXPECT_EQ(countInstructions(fs->spirv, kOpCapability, 1, kCapabilityFloat16), e.float16 ? 1 : 0) << e.what;
    // OpVariable: result type, result id, storage class (operand 3).
    EXPECT_EQ(countInstructions(fs->spirv, kOpVariable, 3, kStorageClassOutput), e.outputs) << e.what;
  }
}

// A plane seen from behind: single-sided it is culled; double-sided it is drawn with normals
// facing the viewer (eye-space z > 0).
TEST_F(Requirements, DoubleSidedBackFacesFaceTheViewerAndSingleSidedOnesAreCulled) {
  for (bool doubleSided : {false, true}) {
    for (BumpMethod method : {BumpMethod::Flat, BumpMethod::NormalMap}) {
      auto scene = makeProceduralScene({.shape = ShapeKind::Plane, .method = method, .normalMapSize = 64});
      ASSERT_TRUE(scene);
      scene->objects[0].material.doubleSided = doubleSided;
      scene->camera = perspectiveCamera({0.3f, 0.2f, -2.5f}, {0, 0, 0}, 45.0f, 1.0f);
      auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 48, .height = 48, .normalAov = true});
      ASSERT_TRUE(r) << r.error().message;
      int covered = 0, facingAway = 0;
      for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
          glm::vec4 n = pixelNormal(r->normals, x, y);
          if (n.w < 0.5f) continue;
          ++covered;
          if (n.z <= 0.0f) ++facingAway;
        }
      if (doubleSided) {
        EXPECT_GT(covered, 48 * 48 / 2) << bumpMethodName(method);
        EXPECT_EQ(facingAway, 0) << bumpMethodName(method);
      } else {
        EXPECT_EQ(covered, 0) << bumpMethodName(method);
      }
    }
  }
}

}  // namespace
}  // namespace wrinkle::test
