// The ladder of bump methods against the exact normal of the displaced surface f + phi n, per
// covered pixel of the same view (two renders with the normal AOV, identical coverage).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gpu_test.h"
#include "oracle.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"
#include "scene/shapes.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 192;

struct AngleStats {
  int pixels = 0;
  double mean = 0, max = 0, p95 = 0;
};

AngleStats compare(const RenderResult& a, const RenderResult& b) {
  std::vector<double> angles;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 na = pixelNormal(a.normals, x, y), nb = pixelNormal(b.normals, x, y);
      if (na.w < 0.5f || nb.w < 0.5f) continue;
      angles.push_back(angleDegrees(glm::vec3(na), glm::vec3(nb)));
    }
  AngleStats s;
  s.pixels = int(angles.size());
  if (angles.empty()) return s;
  std::sort(angles.begin(), angles.end());
  for (double v : angles) s.mean += v;
  s.mean /= double(angles.size());
  s.max = angles.back();
  s.p95 = angles[angles.size() * 95 / 100];
  return s;
}

RenderResult render(ProceduralSceneDesc desc, BumpMethod method) {
  desc.method = method;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(r) << r.error().message;
  return std::move(*r);
}

AngleStats methodError(const ProceduralSceneDesc& desc, BumpMethod method) {
  return compare(render(desc, method), render(desc, BumpMethod::Exact));
}

class BumpMethods : public GpuTest {};

// On a plane n_u = n_v = 0: the terms Blinn drops vanish and his N + D is the exact normal.
TEST_F(BumpMethods, BlinnAnalyticIsExactOnAPlane) {
  for (HeightFunction f : {HeightFunction::Sines, HeightFunction::Bumps, HeightFunction::Bricks}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Plane};
    desc.height = {.function = f, .amplitude = 0.05f, .frequency = 3.0f};
    const AngleStats blinn = methodError(desc, BumpMethod::BlinnAnalytic);
    const AngleStats flat = methodError(desc, BumpMethod::Flat);
    std::printf("plane, %s: blinn-analytic max %.5f deg; flat mean %.2f max %.2f deg\n",
                heightFunctionName(f), blinn.max, flat.mean, flat.max);
    EXPECT_GT(blinn.pixels, kSize * kSize / 2);
    EXPECT_LE(blinn.max, 0.01) << heightFunctionName(f);
    EXPECT_GT(flat.max, 5.0) << "the height must actually tilt the normal for the test to mean anything";
  }
}

// On a sphere of radius r the dropped terms are phi n_u = phi f_u / r, so the exact tangents are
// (1 + phi/r) f_u + phi_u n and the exact normal is parallel to (1 + phi/r) N + D where Blinn has
// N + D. The angle between them is about (phi/r) |D|/|N|: first order in phi times the curvature,
// times the tilt |D|/|N|, which is itself proportional to the amplitude and (in uv units) to 1/r.
// So the error is second order: x4 for twice the amplitude, x4 for half the radius.
TEST_F(BumpMethods, BlinnAnalyticErrorOnASphereGrowsWithAmplitude) {
  std::vector<double> means;
  for (float a : {0.01f, 0.02f, 0.04f}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
    desc.height = {.function = HeightFunction::Sines, .amplitude = a, .frequency = 4.0f};
    const AngleStats s = methodError(desc, BumpMethod::BlinnAnalytic);
    std::printf("sphere, sines, amplitude %.2f: blinn-analytic mean %.4f p95 %.4f max %.4f deg\n", a, s.mean,
                s.p95, s.max);
    means.push_back(s.mean);
  }
  EXPECT_GT(means[0], 0.001);  // not exact: the curvature is felt
  for (std::size_t i = 1; i < means.size(); ++i) {
    EXPECT_GT(means[i] / means[i - 1], 3.4);
    EXPECT_LT(means[i] / means[i - 1], 4.6);
  }
  // Twice the curvature (half the radius) at the same amplitude: about four times the error.
  ProceduralSceneDesc small{.shape = ShapeKind::Sphere};
  small.sphere.radius = 0.5f;
  small.height = {.function = HeightFunction::Sines, .amplitude = 0.02f, .frequency = 4.0f};
  const AngleStats halfRadius = methodError(small, BumpMethod::BlinnAnalytic);
  std::printf("sphere r=0.5, amplitude 0.02: blinn-analytic mean %.4f deg (r=1: %.4f)\n", halfRadius.mean, means[1]);
  EXPECT_GT(halfRadius.mean / means[1], 3.2);
  EXPECT_LT(halfRadius.mean / means[1], 4.8);
}

// The torus has curvature of both signs; Blinn's error is there too, and the exact variant agrees
// with the CPU formula through the normal-map bake of the same height on the plane (below).
TEST_F(BumpMethods, BlinnAnalyticOnATorusIsCloseButNotExact) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Torus};
  desc.height = {.function = HeightFunction::Bumps, .amplitude = 0.02f, .frequency = 8.0f};
  const AngleStats s = methodError(desc, BumpMethod::BlinnAnalytic);
  std::printf("torus, bumps 0.02: blinn-analytic mean %.4f p95 %.4f max %.4f deg\n", s.mean, s.p95, s.max);
  EXPECT_GT(s.pixels, kSize * kSize / 8);
  EXPECT_GT(s.max, 0.01);
  EXPECT_LT(s.mean, 1.0);
}

// A normal map baked on the CPU from the same height (engine/scene/height.cpp), decoded on the GPU,
// against the GPU's exact normal from heights.glsl: the two code paths agree to within the 8-bit
// quantisation bound. Rounding moves each channel by <= 0.5/255, each decoded component by
// <= 1/255, the vector by <= sqrt(3)/255, so its direction by <= 2 sqrt(3)/255 rad = 0.78 deg;
// bilinear filtering between texels only averages such errors. Magnified 2048^2 map, no mips.
// RG8 stores x and y the same way and rebuilds z = sqrt(1 - x^2 - y^2): dz = -(x dx + y dy) / z,
// so with |x| + |y| <= sqrt(2) sin(theta) and z = cos(theta) at the map's steepest tilt theta,
// |dz| <= sqrt(2) tan(theta) / 255 and the bound is 2 sqrt(2 + 2 tan^2 theta) / 255 rad.
TEST_F(BumpMethods, NormalMapBakedFromTheHeightStaysWithinTheEightBitBound) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 2.0f};
  desc.normalMapSize = 2048;
  desc.method = BumpMethod::NormalMap;
  // The steepest tilt of the baked normals (the plane is 2 x 2 units: uSize = vSize = 2).
  double maxTan = 0;
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      const glm::vec3 n = tangentSpaceNormal(evaluateHeight(desc.height, {(x + 0.5f) / 512, (y + 0.5f) / 512}), 2, 2);
      maxTan = std::max(maxTan, std::sqrt(double(n.x) * n.x + double(n.y) * n.y) / n.z);
    }
  const RenderResult exact = render(desc, BumpMethod::Exact);
  for (NormalMapFormat format : {NormalMapFormat::Rgb8, NormalMapFormat::Rg8}) {
    const double bound = format == NormalMapFormat::Rgb8
                             ? glm::degrees(2.0 * std::sqrt(3.0) / 255.0)
                             : glm::degrees(2.0 * std::sqrt(2.0 + 2.0 * maxTan * maxTan) / 255.0);
    desc.normalMapFormat = format;
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene);
    scene->objects[0].material.normalMipmaps = false;
    auto mapped = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
    ASSERT_TRUE(mapped) << mapped.error().message;
    const AngleStats s = compare(*mapped, exact);
    std::printf("plane, sines, %s 2048^2 normal map vs exact: mean %.3f p95 %.3f max %.3f deg (bound %.3f; "
                "steepest tilt %.1f deg)\n",
                normalMapFormatName(format), s.mean, s.p95, s.max, bound, glm::degrees(std::atan(maxTan)));
    EXPECT_GT(s.pixels, kSize * kSize / 2);
    EXPECT_LE(s.max, bound) << normalMapFormatName(format);
  }
}

}  // namespace
}  // namespace wrinkle::test

namespace wrinkle::test {
namespace {

// The GLSL twins (heights.glsl, surfaces.glsl, bump_analytic.glsl) against the C++ references
// (engine/scene/height.cpp, shapes.cpp): at sampled pixels, the ray-cast hit's uv gives the CPU's exact and
// Blinn normals, which the GPU's AOVs must match.
TEST_F(BumpMethods, GpuExactAndBlinnNormalsMatchTheCppReferences) {
  for (ShapeKind shape : {ShapeKind::Sphere, ShapeKind::Torus}) {
    for (HeightFunction f : {HeightFunction::Sines, HeightFunction::Bumps, HeightFunction::Bricks}) {
      ProceduralSceneDesc desc{.shape = shape};
      desc.height = {.function = f, .amplitude = 0.03f, .frequency = 4.0f};
      for (BumpMethod method : {BumpMethod::Exact, BumpMethod::BlinnAnalytic}) {
        desc.method = method;
        auto scene = makeProceduralScene(desc);
        ASSERT_TRUE(scene);
        auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
        ASSERT_TRUE(r);
        const SceneObject& obj = scene->objects[0];
        const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(scene->camera.view * obj.model)));
        double worst = 0;
        int n = 0;
        for (int y = 2; y < kSize; y += 5)
          for (int x = 2; x < kSize; x += 5) {
            const glm::vec4 got = pixelNormal(r->normals, x, y);
            if (got.w < 0.5f) continue;
            glm::vec3 origin, dir;
            pixelRay(scene->camera, x, y, kSize, kSize, origin, dir);
            auto hit = intersect(obj, scene->camera.view, origin, dir);
            if (!hit || hit->minBarycentric < 1e-3f) continue;
            const SurfacePoint sp = shape == ShapeKind::Sphere ? evaluateSphere(desc.sphere, hit->uv)
                                                                : evaluateTorus(desc.torus, hit->uv);
            // Stay off the sphere's poles, where f_u vanishes and the frame is a limit.
            if (glm::length(sp.dPdu) < 0.05f) continue;
            const HeightSample h = evaluateHeight(desc.height, hit->uv);
            const glm::vec3 cpu = method == BumpMethod::Exact ? displacedNormal(sp, h) : blinnNormal(sp, h);
            worst = std::max(worst, angleDegrees(glm::vec3(got), nm * cpu));
            ++n;
          }
        std::printf("%s, %s, %s: GPU vs C++ max %.4f deg over %d pixels\n", shapeName(shape),
                    heightFunctionName(f), bumpMethodName(method), worst, n);
        EXPECT_GT(n, 200);
        // The only difference is where the uv comes from (the GPU interpolates it at the pixel
        // centre, the CPU at the ray hit) and float rounding (measured: <= 0.005 deg).
        EXPECT_LT(worst, 0.05) << shapeName(shape) << " " << heightFunctionName(f) << " " << bumpMethodName(method);
      }
    }
  }
}

}  // namespace
}  // namespace wrinkle::test

namespace wrinkle::test {
namespace {

AngleStats between(const ProceduralSceneDesc& base, BumpMethod a, BumpMethod b, bool flipA = false) {
  ProceduralSceneDesc da = base, db = base;
  da.method = a;
  db.method = b;
  auto sa = makeProceduralScene(da), sb = makeProceduralScene(db);
  EXPECT_TRUE(sa && sb);
  sa->objects[0].material.debugFlipScreenY = flipA;
  auto ra = renderOffscreen(gpu(), compiler(), *sa, {.width = kSize, .height = kSize, .normalAov = true});
  auto rb = renderOffscreen(gpu(), compiler(), *sb, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(ra && rb);
  return compare(*ra, *rb);
}

TEST_F(BumpMethods, BlinnHeightWithCentralDifferencesIsCloseToBlinnAnalytic) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.03f, .frequency = 4.0f};
  desc.normalMapSize = 1024;  // the height texture's size
  for (HeightFilter f : {HeightFilter::Forward, HeightFilter::Central, HeightFilter::Sobel, HeightFilter::Gather}) {
    desc.heightFilter = f;
    const AngleStats s = between(desc, BumpMethod::BlinnHeight, BumpMethod::BlinnAnalytic);
    std::printf("sphere, sines, 1024^2 height, %s differences vs blinn-analytic: mean %.3f p95 %.3f max %.3f deg\n",
                heightFilterName(f), s.mean, s.p95, s.max);
    EXPECT_GT(s.pixels, kSize * kSize / 4);
    // Central differences (the bound) and the gather (the cheap path, also second order
    // at the quad's centre) stay within half a degree on average.
    if (f == HeightFilter::Central || f == HeightFilter::Gather) {
      EXPECT_LE(s.mean, 0.5) << heightFilterName(f);
    }
    // The default's differences are taken at upload and their mips filtered (the four taps of the
    // height's mips, before, measured 0.081 deg mean here; one tap of the differences 0.028).
    if (f == HeightFilter::Central) {
      EXPECT_LE(s.mean, 0.05);
    }
  }
}

// blinn-height's default path, central differences as one tap of the differences taken at upload,
// against the four taps of the height texture it replaces (Material::debugHeightTaps): where the
// texture is magnified the two are the same function (the lerp of the differences is the
// difference of the lerps: equal but for the RGBA16F rounding of the differences); minified (the
// bench's sphere with bumps, its 512^2 map about 2x minified at 192^2), the mips of the
// differences must be at least as close to the exact normal as four taps of the height's mips.
TEST_F(BumpMethods, BlinnHeightOneTapIsTheFourTapsWithNoLossAgainstExact) {
  const auto renderWith = [](ProceduralSceneDesc desc, bool taps, bool ortho, BumpMethod method) {
    desc.method = method;
    auto scene = makeProceduralScene(desc);
    EXPECT_TRUE(scene);
    scene->objects[0].material.debugHeightTaps = taps;
    if (ortho) scene->camera = orthographicCamera({0, 0, 3}, {0, 0, 0}, 1.0f, 1.0f);
    auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
    EXPECT_TRUE(r) << r.error().message;
    return std::move(*r);
  };
  ProceduralSceneDesc magnified{.shape = ShapeKind::Plane};
  magnified.height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 2.0f};
  magnified.normalMapSize = 64;  // 3 pixels per texel
  const AngleStats same = compare(renderWith(magnified, false, true, BumpMethod::BlinnHeight),
                                  renderWith(magnified, true, true, BumpMethod::BlinnHeight));
  ProceduralSceneDesc minified{.shape = ShapeKind::Sphere};  // bumps, amplitude 0.02, frequency 12
  const RenderResult exact = renderWith(minified, false, false, BumpMethod::Exact);
  const AngleStats oneTap = compare(renderWith(minified, false, false, BumpMethod::BlinnHeight), exact);
  const AngleStats fourTaps = compare(renderWith(minified, true, false, BumpMethod::BlinnHeight), exact);
  std::printf("blinn-height central, magnified: one tap vs four taps max %.5f deg; minified vs exact: "
              "one tap mean %.3f p95 %.3f max %.3f, four taps mean %.3f p95 %.3f max %.3f deg\n",
              same.max, oneTap.mean, oneTap.p95, oneTap.max, fourTaps.mean, fourTaps.p95, fourTaps.max);
  EXPECT_GT(same.pixels, kSize * kSize * 9 / 10);
  EXPECT_LE(same.max, 0.01);
  EXPECT_GT(oneTap.pixels, kSize * kSize / 4);
  EXPECT_LE(oneTap.mean, fourTaps.mean);
  EXPECT_LE(oneTap.p95, fourTaps.p95);
}

// Minified, the mips decide: RG8's levels must average the full vectors (z rebuilt per texel) and
// renormalize, as RGB8's do. A map whose columns alternate n1 = (sin 60, 0, cos 60) and n2 = (0, 0, 1)
// is uniform from level 1 down, holding normalize(n1 + n2): 30 degrees of tilt. Averaging x and y
// alone would store (sin 60 / 2, 0) and rebuild z from it: 25.7 degrees. 2048^2 map over a face-on
// plane of 192^2 pixels: LOD 3.4, so no pixel reads level 0.
TEST_F(BumpMethods, Rg8MipsAverageTheFullVectorsAsRgb8MipsDo) {
  const int n = 2048;
  auto code = [](double v) { return std::uint8_t(std::lround(255.0 * (0.5 * v + 0.5))); };
  const glm::dvec3 n1(std::sin(glm::radians(60.0)), 0.0, std::cos(glm::radians(60.0))), n2(0.0, 0.0, 1.0);
  ImageData rgb = ImageData::make(n, n, 4, PixelType::U8), rg = ImageData::make(n, n, 2, PixelType::U8);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const glm::dvec3 v = x % 2 ? n2 : n1;
      std::uint8_t* a = rgb.data<std::uint8_t>() + (std::size_t(y) * n + x) * 4;
      std::uint8_t* b = rg.data<std::uint8_t>() + (std::size_t(y) * n + x) * 2;
      a[0] = b[0] = code(v.x);
      a[1] = b[1] = code(v.y);
      a[2] = code(v.z);
      a[3] = 255;
    }
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = BumpMethod::NormalMap, .normalMapSize = 4};
  std::vector<RenderResult> r;
  for (bool twoChannel : {false, true}) {
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene);
    scene->camera = orthographicCamera({0, 0, 3}, {0, 0, 0}, 1.0f, 1.0f);
    Material& m = scene->objects[0].material;
    m.normalMap = std::make_shared<ImageData>(twoChannel ? rg : rgb);
    m.normalMapFormat = twoChannel ? VK_FORMAT_R8G8_UNORM : VK_FORMAT_R8G8B8A8_UNORM;
    auto out = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
    ASSERT_TRUE(out) << out.error().message;
    r.push_back(std::move(*out));
  }
  double tilt = 0;  // mean angle of the RGB8 render's normals to the plane's (eye-space +z)
  int covered = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (const glm::vec4 p = pixelNormal(r[0].normals, x, y); p.w >= 0.5f) {
        tilt += angleDegrees(glm::vec3(p), {0, 0, 1});
        ++covered;
      }
  tilt /= std::max(covered, 1);
  const AngleStats s = compare(r[1], r[0]);
  std::printf("stripes of 60 and 0 degrees, minified: rgb8 tilt %.2f deg (expect 30); rg8 vs rgb8 mean %.3f max %.3f deg\n",
              tilt, s.mean, s.max);
  EXPECT_GT(covered, kSize * kSize / 2);
  EXPECT_NEAR(tilt, 30.0, 0.5);
  EXPECT_LE(s.max, 0.5);  // 8-bit rounding of the stored levels; the x, y average would be 4.3 deg off
}

// Where the bump texture is magnified (LOD < 0 everywhere), trilinear filtering reads level 0
// bilinearly: the explicit-LOD "level0" path must give the same normals, only cheaper. Nearest
// must not (it is a different filter), which shows the comparison can fail. Face-on plane, 64^2
// map over 192^2 pixels: 3 pixels per texel.
TEST_F(BumpMethods, Level0SamplingEqualsTrilinearWhereTheMapIsMagnified) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 2.0f};
  desc.normalMapSize = 64;
  for (BumpMethod method : {BumpMethod::NormalMap, BumpMethod::BlinnHeight}) {
    desc.method = method;
    std::vector<RenderResult> r;
    for (TextureSampling sampling : {TextureSampling::Trilinear, TextureSampling::Level0, TextureSampling::Nearest}) {
      desc.bumpSampling = sampling;
      auto scene = makeProceduralScene(desc);
      ASSERT_TRUE(scene);
      scene->camera = orthographicCamera({0, 0, 3}, {0, 0, 0}, 1.0f, 1.0f);
      auto out = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
      ASSERT_TRUE(out) << out.error().message;
      r.push_back(std::move(*out));
    }
    const AngleStats level0 = compare(r[1], r[0]), nearest = compare(r[2], r[0]);
    std::printf("%s, magnified 3x: level0 vs trilinear max %.5f deg; nearest vs trilinear mean %.3f deg\n",
                bumpMethodName(method), level0.max, nearest.mean);
    EXPECT_GT(level0.pixels, kSize * kSize * 9 / 10);
    EXPECT_LE(level0.max, 0.01) << bumpMethodName(method);
    EXPECT_GT(nearest.mean, 0.1) << bumpMethodName(method);
  }
}

// fp16 shading against fp32, for every method, on the sphere (poles, rim and all). float16_t has a
// unit roundoff of u = 2^-11 = 4.9e-4. The normal passes through about ten rounded stages (the
// conversion of its inputs, the decode or N + D, the frame's normalizations and Gram-Schmidt, the
// matrix product, the last normalization), each moving its direction by at most a few u: 16 u =
// 0.45 deg bounds the typical (p95) pixel, and the mean must be far below it. A flushed
// intermediate (as the surface gradient's 1e-9-sized vector would be if converted before its
// normalization) costs whole degrees and fails.
TEST_F(BumpMethods, Fp16ShadingStaysWithinItsRoundingBoundOfFp32) {
  const double u = std::ldexp(1.0, -11), bound = glm::degrees(16 * u);
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
  desc.height = {.function = HeightFunction::Bumps, .amplitude = 0.03f, .frequency = 6.0f};
  desc.normalMapSize = 512;
  desc.displacedSegments = 64;
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::BlinnAnalytic, BumpMethod::BlinnHeight, BumpMethod::NormalMap,
                            BumpMethod::NormalMapCotangent, BumpMethod::SurfaceGradient, BumpMethod::Displaced}) {
    desc.method = method;
    std::vector<RenderResult> r;
    for (ShadingPrecision p : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
      desc.precision = p;
      r.push_back(render(desc, method));
    }
    const AngleStats s = compare(r[1], r[0]);
    std::printf("%-21s fp16 vs fp32: mean %.4f p95 %.4f max %.4f deg (p95 bound %.3f)\n", bumpMethodName(method),
                s.mean, s.p95, s.max, bound);
    EXPECT_GT(s.pixels, kSize * kSize / 4);
    EXPECT_LE(s.p95, bound) << bumpMethodName(method);
    EXPECT_LE(s.mean, bound / 4) << bumpMethodName(method);
  }
}

// The normal AOV is unit length in fp32 whatever the shading precision: users compare two AOVs by
// acos(dot()), and a float16_t normal is unit only to fp16's rounding (up to 4e-4 off). fp32
// normalization leaves a few float ulps: 1e-5 separates the two by a factor of 40.
TEST_F(BumpMethods, NormalAovIsUnitLengthInFp16Variants) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
  desc.height = {.function = HeightFunction::Bumps, .amplitude = 0.03f, .frequency = 6.0f};
  desc.precision = ShadingPrecision::Fp16;
  desc.normalMapSize = 256;
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::NormalMap, BumpMethod::BlinnAnalytic}) {
    const RenderResult r = render(desc, method);
    double worst = 0;
    int covered = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const glm::vec4 n = pixelNormal(r.normals, x, y);
        if (n.w < 0.5f) continue;
        ++covered;
        worst = std::max(worst, std::abs(double(glm::length(glm::vec3(n))) - 1.0));
      }
    std::printf("%-16s fp16: worst | |n| - 1 | = %.2e over %d pixels\n", bumpMethodName(method),
                worst, covered);
    EXPECT_GT(covered, kSize * kSize / 4);
    EXPECT_LE(worst, 1e-5) << bumpMethodName(method);
  }
}

// The cotangent frame must match the vertex tangent frame, and only with the right sign of
// Vulkan's screen-space y (which grows downward): with the other sign it fails.
TEST_F(BumpMethods, CotangentFrameMatchesVertexFrameOnlyWithVulkansScreenY) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.03f, .frequency = 3.0f};
  const AngleStats right = between(desc, BumpMethod::NormalMapCotangent, BumpMethod::NormalMap);
  const AngleStats wrong = between(desc, BumpMethod::NormalMapCotangent, BumpMethod::NormalMap, true);
  std::printf("sphere: cotangent vs vertex frame mean %.3f p95 %.3f deg; with the flipped y: mean %.3f deg\n",
              right.mean, right.p95, wrong.mean);
  EXPECT_LE(right.mean, 1.0);
  EXPECT_GT(wrong.mean, 5.0);
}

TEST_F(BumpMethods, SurfaceGradientMatchesTheExactNormalOnlyWithConsistentScreenY) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 2.0f};
  desc.normalMapSize = 1024;
  const AngleStats right = between(desc, BumpMethod::SurfaceGradient, BumpMethod::Exact);
  const AngleStats wrong = between(desc, BumpMethod::SurfaceGradient, BumpMethod::Exact, true);
  std::printf("plane: surface gradient vs exact mean %.3f p95 %.3f deg; with the flipped y: mean %.3f deg\n",
              right.mean, right.p95, wrong.mean);
  EXPECT_LE(right.mean, 1.0);
  EXPECT_GT(wrong.mean, 5.0);
}

// The real geometry converges to the exact normal as the mesh gets denser: the error of its
// interpolated vertex normals (against the exact normal at the same uv, on the same displaced mesh)
// falls at every step.
// Both geometries: the CPU's dense mesh, and the GPU's tessellation of a 16-segment mesh at levels
// 1, 2, 4, 8 (displace.tese).
TEST_F(BumpMethods, DisplacedConvergesToTheExactNormalAsTessellationRises) {
  for (Displacement displacement : {Displacement::Mesh, Displacement::Tessellation}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere};
    desc.height = {.function = HeightFunction::Bumps, .amplitude = 0.03f, .frequency = 6.0f};
    desc.displaceMesh = true;
    desc.displacement = displacement;
    std::vector<double> means;
    for (int segments : {16, 32, 64, 128}) {
      desc.displacedSegments = segments;
      const AngleStats s = between(desc, BumpMethod::Displaced, BumpMethod::Exact);
      std::printf("displaced sphere (%s), %3d segments: mean %.3f p95 %.3f max %.3f deg\n",
                  displacementName(displacement), segments, s.mean, s.p95, s.max);
      EXPECT_GT(s.pixels, kSize * kSize / 4);
      means.push_back(s.mean);
    }
    for (std::size_t i = 1; i < means.size(); ++i) EXPECT_LT(means[i], means[i - 1]) << displacementName(displacement);
    EXPECT_LT(means.back(), 0.5) << displacementName(displacement);
  }
}

// float16_t squares only up to 256: a camera 500 units away must still light the surface as in
// fp32 (the view vector is normalized in float before it is converted). Bound: Phong's few fp16
// operations leave a relative colour error of about 4 u = 2e-3, which sRGB's steepest slope
// (12.92, in the darks) turns into 2e-3 * 12.92 * 255 = 6.5 codes: 8 codes. Squaring the distance
// in fp16 zeroes the view vector and drops the highlight (70 codes).
TEST_F(BumpMethods, Fp16ShadingSurvivesADistantCamera) {
  std::vector<RenderResult> r;
  for (ShadingPrecision p : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
    auto scene = makeProceduralScene({.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap, .precision = p});
    ASSERT_TRUE(scene);
    scene->camera = orthographicCamera({0, 0, 500}, {0, 0, 0}, 1.2f, 1.0f, 400.0f, 600.0f);
    scene->light = {.position = {1, 1, 1}, .directional = true};
    auto out = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize});
    ASSERT_TRUE(out) << out.error().message;
    r.push_back(std::move(*out));
  }
  int worst = 0;
  for (std::size_t i = 0; i < r[0].color.pixels.size(); ++i)
    worst = std::max(worst, std::abs(int(r[0].color.data<std::uint8_t>()[i]) - int(r[1].color.data<std::uint8_t>()[i])));
  std::printf("camera 500 units away: fp16 vs fp32 colour, worst %d codes\n", worst);
  EXPECT_LE(worst, 8);
}

// GPU displacement builds no tangent frame: a method that needs one is refused, naming the way out.
TEST_F(BumpMethods, TessellationRefusesMethodsThatNeedTangents) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap, .normalMapSize = 16};
  desc.displaceMesh = true;
  desc.displacement = Displacement::Tessellation;
  auto scene = makeProceduralScene(desc);
  ASSERT_TRUE(scene);
  auto out = renderOffscreen(gpu(), compiler(), *scene, {.width = 32, .height = 32});
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("--displacement mesh"), std::string::npos) << out.error().message;
}

// The GPU's displacement and the CPU's build the same surface: their shading normals (each the
// interpolated exact vertex normals of its own triangulation) agree closely, and far more closely
// than either agrees with the undisplaced sphere. 256 segments is level 8 on a 32-segment mesh, not
// level 16 on the 16-segment one, where lavapipe drops patches (which this test catches: holes
// show the background and its normals are uncovered, so coverage must match too).
TEST_F(BumpMethods, TessellatedAndCpuDisplacedGeometryAgree) {
  for (int segments : {128, 256}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = BumpMethod::Displaced};
    desc.height = {.function = HeightFunction::Bumps, .amplitude = 0.03f, .frequency = 6.0f};
    desc.displacedSegments = segments;
    const RenderResult mesh = render(desc, BumpMethod::Displaced);
    desc.displacement = Displacement::Tessellation;
    const RenderResult tess = render(desc, BumpMethod::Displaced);
    ASSERT_FALSE(tess.draws.empty());
    EXPECT_EQ(tess.draws[0].vertexStreams.size(), 1u) << "a tessellated draw streams (u, v) only";
    int coverageDiffers = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        coverageDiffers += (pixelNormal(mesh.normals, x, y).w >= 0.5f) != (pixelNormal(tess.normals, x, y).w >= 0.5f);
    const AngleStats s = compare(tess, mesh), flat = compare(mesh, render(desc, BumpMethod::Flat));
    std::printf("%d segments: tessellated vs CPU mesh mean %.3f p95 %.3f deg, coverage differs at %d pixels; mesh vs "
                "undisplaced mean %.3f deg\n",
                segments, s.mean, s.p95, coverageDiffers, flat.mean);
    EXPECT_GT(s.pixels, kSize * kSize / 4);
    EXPECT_LT(s.mean, 0.5) << segments;
    EXPECT_LT(s.mean, flat.mean / 4) << segments;
    EXPECT_LT(coverageDiffers, kSize) << segments << ": the silhouettes differ only along the bumpy rim";
  }
}

}  // namespace
}  // namespace wrinkle::test
