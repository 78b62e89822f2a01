// The extremes suite, numerics: every method through the inputs where renderers produce NaN, black
// pixels or silently wrong light (docs/extremes.md has the table of cases, bounds and guards).
#include <glm/gtc/matrix_transform.hpp>

#include "extremes.h"
#include "scene/procedural_scene.h"
#include "scene/shapes.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 64;

const BumpMethod kMethods[] = {BumpMethod::Flat,
                               BumpMethod::NormalMap,
                               BumpMethod::BlinnAnalytic,
                               BumpMethod::BlinnHeight,
                               BumpMethod::NormalMapCotangent,
                               BumpMethod::SurfaceGradient,
                               BumpMethod::Displaced,
                               BumpMethod::Exact};

// The README's bless bounds (mean degrees off the exact normal), for the views where the methods
// work as designed; flat has none.
double meanBound(BumpMethod m) {
  switch (m) {
    case BumpMethod::BlinnAnalytic:
      return 0.25;
    case BumpMethod::NormalMapCotangent:
      return 2.0;
    case BumpMethod::Displaced:
      return 3.0;
    case BumpMethod::Flat:
      return 180.0;
    default:
      return 1.0;
  }
}

struct Case {
  std::string name;
  ProceduralSceneDesc desc;
  glm::mat4 model{1.0f};
  std::optional<Camera> camera;
  std::optional<Light> light;
  // Where the README's bounds apply: every method, only those computing from the exact surface
  // (blinn-analytic and exact; the textures are baked to the equator's scale), or none (sound
  // only, numbers printed).
  enum class Bounds { All, Analytic, None } bounds = Bounds::All;
};

Scene build(const Case& c, BumpMethod method, ShadingPrecision precision) {
  ProceduralSceneDesc desc = c.desc;
  desc.method = method;
  desc.precision = precision;
  desc.displacedSegments = 128;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << c.name << ": " << scene.error().message;
  scene->objects[0].model = c.model;
  if (c.camera) scene->camera = *c.camera;
  if (c.light) scene->light = *c.light;
  return std::move(*scene);
}

// Every method in fp32 and fp16 against the exact normal (fp32) of the same view.
void sweep(const Case& c) {
  const RenderResult exact = renderAov(build(c, BumpMethod::Exact, ShadingPrecision::Fp32), kSize);
  expectSound(exact, c.name + ", exact");
  EXPECT_GE(checkAov(exact.normals).covered, 50) << c.name;
  for (BumpMethod method : kMethods)
    for (ShadingPrecision precision : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
      const std::string what =
          c.name + ", " + bumpMethodName(method) + ", " + shadingPrecisionName(precision);
      const RenderResult r = renderAov(build(c, method, precision), kSize);
      expectSound(r, what);
      const AngleStats s = aovAngles(r, exact);
      std::printf("%-44s mean %8.4f p99 %8.4f max %8.4f deg off exact\n", what.c_str(), s.mean,
                  s.p99, s.max);
      const bool analytic = method == BumpMethod::BlinnAnalytic || method == BumpMethod::Exact;
      if (c.bounds == Case::Bounds::All || (c.bounds == Case::Bounds::Analytic && analytic)) {
        EXPECT_LT(s.mean, meanBound(method)) << what;
      }
    }
}

ProceduralSceneDesc shape(ShapeKind kind, float amplitude = 0.02f) {
  ProceduralSceneDesc d{.shape = kind};
  d.height = {.function = HeightFunction::Sines, .amplitude = amplitude, .frequency = 4.0f};
  d.normalMapSize = 256;
  d.sphere = {.radius = 1.0f, .segmentsU = 64, .segmentsV = 32};
  d.torus.segmentsU = 64;
  d.torus.segmentsV = 32;
  return d;
}

// The poles, where f_u = 0 and a bump's u-derivative has no limit: the baked textures hold the
// equator's scale (their error grows to 2 deg mean), so only the analytic methods keep the bounds.
TEST_F(GpuTest, ExtremesPolesOfTheSphere) {
  sweep({.name = "north pole",
         .desc = shape(ShapeKind::Sphere),
         .camera = perspectiveCamera({0.0f, 3.0f, 0.0f}, {0, 0, 0}, 40.0f, 1.0f),
         .bounds = Case::Bounds::Analytic});
  sweep({.name = "south pole",
         .desc = shape(ShapeKind::Sphere),
         .camera = perspectiveCamera({0.3f, -3.0f, 0.2f}, {0, 0, 0}, 40.0f, 1.0f),
         .bounds = Case::Bounds::Analytic});
}

// The cone's apex, where f_u = 0 and the normal is a different limit along every u: no method has a
// bound there (Blinn's dropped term phi n_u grows as 1/v against f_u; the normal map is baked to
// the base rim's scale), so sound only, numbers printed; the side view holds the README's bounds.
TEST_F(GpuTest, ExtremesConeApex) {
  sweep({.name = "cone apex from above",
         .desc = shape(ShapeKind::Cone),
         .camera = perspectiveCamera({0.3f, 2.4f, 0.9f}, {0.0f, 0.5f, 0.0f}, 30.0f, 1.0f),
         .bounds = Case::Bounds::None});
  sweep(
      {.name = "cone from the side", .desc = shape(ShapeKind::Cone), .bounds = Case::Bounds::None});
}

TEST_F(GpuTest, ExtremesMirroringNodeTransform) {
  sweep({.name = "sphere mirrored in x",
         .desc = shape(ShapeKind::Sphere),
         .model = glm::scale(glm::mat4(1.0f), {-1.0f, 1.0f, 1.0f})});
  sweep({.name = "torus mirrored in y and z",
         .desc = shape(ShapeKind::Torus),
         .model = glm::scale(glm::mat4(1.0f), {1.0f, -1.0f, -1.0f})});
}

// 1e-8: equal to flat within rounding (checked against flat below); 2e3 = 1e3 times the plane's
// size: the bump is a wall of slopes up to 1e4, outside every approximation: sound only.
TEST_F(GpuTest, ExtremesBumpAmplitude) {
  sweep({.name = "plane amplitude 1e-8", .desc = shape(ShapeKind::Plane, 1e-8f)});
  sweep({.name = "sphere amplitude 1e-8", .desc = shape(ShapeKind::Sphere, 1e-8f)});
  sweep({.name = "plane amplitude 2e3",
         .desc = shape(ShapeKind::Plane, 2e3f),
         .bounds = Case::Bounds::None});
  sweep({.name = "sphere amplitude 2e3",
         .desc = shape(ShapeKind::Sphere, 2e3f),
         .bounds = Case::Bounds::None});
  // Where the answer is known at 2e3 it holds in fp16 as in fp32: exact on both shapes and
  // blinn-analytic on the plane (exact there) within fp16's rounding of a unit vector (0.1 deg).
  // Their unnormalized normals reach 1e10 (phi_u 1e5): past fp16's 65504 unless scaled first.
  for (ShapeKind kind : {ShapeKind::Plane, ShapeKind::Sphere}) {
    const Case c{.name = "2e3", .desc = shape(kind, 2e3f)};
    const RenderResult exact =
        renderAov(build(c, BumpMethod::Exact, ShadingPrecision::Fp32), kSize);
    for (BumpMethod method : {BumpMethod::Exact, BumpMethod::BlinnAnalytic}) {
      if (kind != ShapeKind::Plane && method != BumpMethod::Exact) continue;
      const AngleStats s =
          aovAngles(renderAov(build(c, method, ShadingPrecision::Fp16), kSize), exact);
      EXPECT_LT(s.max, 0.1) << shapeName(kind) << " " << bumpMethodName(method)
                            << " fp16 at amplitude 2e3";
    }
  }
}

// At amplitude 1e-8 every method draws what it draws with no bump at all (amplitude 0): within
// fp32 rounding (0.01 deg), fp16's of a unit vector (0.1 deg); the normal maps within their 8-bit
// bound (0.78 deg: a slope of 1e-8 encodes x = 0 as 127.5 rounded, to 127 or 128 by its sign, one
// code apart from the amplitude-0 map's 128). (With no bump, the methods differ
// from flat only by what they are: the normal maps by their flat texel (128, 128, 255), 0.32 deg;
// those on the exact sphere by the tessellation's interpolated normal, 0.12 deg; printed.)
TEST_F(GpuTest, ExtremesTinyAmplitudeIsNoBump) {
  for (ShapeKind kind : {ShapeKind::Plane, ShapeKind::Sphere}) {
    const Case tiny{.name = "tiny", .desc = shape(kind, 1e-8f)},
        none{.name = "none", .desc = shape(kind, 0.0f)};
    const RenderResult flat =
        renderAov(build(none, BumpMethod::Flat, ShadingPrecision::Fp32), kSize);
    for (BumpMethod method : kMethods)
      for (ShadingPrecision precision : {ShadingPrecision::Fp32, ShadingPrecision::Fp16}) {
        const RenderResult zero = renderAov(build(none, method, precision), kSize);
        const RenderResult r = renderAov(build(tiny, method, precision), kSize);
        expectSound(r, "amplitude 1e-8");
        const AngleStats s = aovAngles(r, zero), f = aovAngles(zero, flat);
        std::printf(
            "%s amplitude 1e-8, %s %s: max %.5f deg off amplitude 0 (which is %.4f off flat)\n",
            shapeName(kind), bumpMethodName(method), shadingPrecisionName(precision), s.max, f.max);
        const bool map =
            method == BumpMethod::NormalMap || method == BumpMethod::NormalMapCotangent;
        const double bound = map ? 0.78 : precision == ShadingPrecision::Fp16 ? 0.1 : 0.01;
        EXPECT_LT(s.max, bound) << shapeName(kind) << " " << bumpMethodName(method);
      }
  }
}

// UV magnitudes: the plane's uv spans [0, 1e6] (float steps of 1/16 there: the texture methods see
// the pattern at 16 points per repeat, minified a million times) and [0, 1e-7] (one point of the
// pattern across the whole plane). No bound against exact holds for the texture methods (the
// first aliases, the second is constant): sound only, numbers printed; blinn-analytic and exact
// evaluate the same height at the same uv and agree on a plane (checked within 0.05 deg).
TEST_F(GpuTest, ExtremesUvMagnitudes) {
  for (float scale : {1e6f, 1e-7f}) {
    Case c{.name = scale > 1 ? "plane uv 1e6" : "plane uv 1e-7",
           .desc = shape(ShapeKind::Plane),
           .bounds = Case::Bounds::None};
    c.desc.plane.uvScale = scale;
    sweep(c);
    const RenderResult exact =
        renderAov(build(c, BumpMethod::Exact, ShadingPrecision::Fp32), kSize);
    const AngleStats s = aovAngles(
        renderAov(build(c, BumpMethod::BlinnAnalytic, ShadingPrecision::Fp32), kSize), exact);
    EXPECT_LT(s.max, 0.05) << c.name;
  }
}

// Grazing light and view. The plane lit along its surface (N.L = 1e-6, 0, -1e-6 exactly before
// the bump, of both signs after) seen at 4 degrees; the sphere lit from the side, so the
// terminator (N.L through 0) crosses the middle, its rim seen edge-on (N.V down to 0, negative
// where a bump tilts away). Sound only: the bounds hold for views at ordinary angles.
TEST_F(GpuTest, ExtremesGrazingLightAndView) {
  for (float elevation : {1e-6f, 0.0f, -1e-6f}) {
    char name[64];
    std::snprintf(name, sizeof name, "plane lit at elevation %g", elevation);
    Case c{.name = name, .desc = shape(ShapeKind::Plane), .bounds = Case::Bounds::None};
    c.camera = perspectiveCamera({0.0f, -2.6f, 0.18f}, {0.0f, 0.0f, 0.0f}, 40.0f, 1.0f);
    c.light = Light{.position = {1.0f, 0.0f, elevation}, .directional = true};
    sweep(c);
    // Flat, N.L <= 1e-6: ambient only (diffuse 0.8e-6, no highlight where N.L <= 0), to the code.
    const Scene flat = build(c, BumpMethod::Flat, ShadingPrecision::Fp32);
    const RenderResult r = renderAov(flat, kSize);
    const Material& m = flat.objects[0].material;
    int off = 0, covered = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        if (pixelNormal(r.normals, x, y).w < 0.5f) continue;
        ++covered;
        const glm::vec3 got = pixelRgb(r.color, x, y);
        for (int k = 0; k < 3; ++k)
          off += std::abs(got[k] -
                          float(srgbEncode(m.ka * m.baseColor[k] * flat.light.ambient[k]))) > 1.0f;
      }
    EXPECT_GT(covered, 300) << name;
    EXPECT_EQ(off, 0) << name << ": pixels lit beyond ambient";
  }
  Case sphere{.name = "sphere terminator and rim",
              .desc = shape(ShapeKind::Sphere),
              .bounds = Case::Bounds::None};
  sphere.camera = perspectiveCamera({0.0f, 0.0f, 3.2f}, {0, 0, 0}, 40.0f, 1.0f);
  sphere.light = Light{.position = {1.0f, 0.0f, 0.0f}, .directional = true};
  sweep(sphere);
}

}  // namespace
}  // namespace wrinkle::test
