// The GPU forward pass against an independent CPU evaluation (oracle.h) of the same Phong formula
// with the same normal, at sampled pixels: within 2/255 per channel. This is how we know the GPU
// path computes what the lecture says without trusting our own output.
#include <cmath>

#include "gpu_test.h"
#include "oracle.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"

namespace wrinkle::test {
namespace {

// Bilinear sample of a 4-channel U16 image at uv, wrapping (REPEAT), texel centres at +0.5:
// what a linear-filtered sampler returns from a single mip level.
glm::vec3 sampleBilinear(const ImageData& img, glm::vec2 uv) {
  const float fx = uv.x * float(img.width) - 0.5f, fy = uv.y * float(img.height) - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float ax = fx - float(x0), ay = fy - float(y0);
  auto texel = [&](int x, int y) {
    x = ((x % img.width) + img.width) % img.width;
    y = ((y % img.height) + img.height) % img.height;
    return glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
  };
  return glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), ax),
                  glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), ax), ay);
}

// The shading normal the CPU expects at a hit: the interpolated normal, or the normal-map normal
// decoded in the re-orthonormalized interpolated frame (glTF: n = normalize(2 rgb - 1), B = w N x T).
glm::vec3 expectedNormal(const Hit& hit, const Material& m) {
  glm::vec3 N = glm::normalize(hit.normalView);
  if (m.method != BumpMethod::NormalMap) return N;
  glm::vec3 T = glm::normalize(glm::vec3(hit.tangentView) - N * glm::dot(N, glm::vec3(hit.tangentView)));
  glm::vec3 B = (hit.tangentView.w < 0 ? -1.0f : 1.0f) * glm::cross(N, T);
  glm::vec3 n = 2.0f * sampleBilinear(*m.normalMap, hit.uv) - 1.0f;
  n = glm::normalize(n * glm::vec3(m.normalScale, m.normalScale, 1.0f));
  return glm::normalize(n.x * T + n.y * B + n.z * N);
}

struct Comparison {
  int compared = 0, background = 0, skipped = 0, failures = 0;
  double maxColorError = 0, maxNormalAngle = 0;
};

Comparison compareWithOracle(const Scene& scene, const RenderResult& r, int step) {
  Comparison c;
  const SceneObject& obj = scene.objects.at(0);
  const int w = r.color.width, h = r.color.height;
  for (int y = step / 2; y < h; y += step)
    for (int x = step / 2; x < w; x += step) {
      glm::vec3 origin, dir;
      pixelRay(scene.camera, x, y, w, h, origin, dir);
      auto hit = intersect(obj, scene.camera.view, origin, dir);
      const glm::vec4 gpuN = pixelNormal(r.normals, x, y);
      const bool gpuCovered = gpuN.w > 0.5f;
      if (bool(hit) != gpuCovered) {
        // Only a silhouette pixel may disagree: its centre is within rounding of an edge.
        if (hit && hit->minBarycentric < 0.02f) { ++c.skipped; continue; }
        if (!hit) { ++c.skipped; continue; }  // (checked below: skipped stays small)
        ++c.failures;
        ADD_FAILURE() << "pixel (" << x << "," << y << "): CPU hit but GPU empty";
        continue;
      }
      glm::vec3 expected;
      if (!hit) {
        for (int k = 0; k < 3; ++k) expected[k] = float(srgbEncode(scene.background[k]));
        ++c.background;
      } else {
        const glm::vec3 N = expectedNormal(*hit, obj.material);
        const glm::vec3 V = glm::normalize(-hit->positionView);
        const glm::vec3 L = lightDirection(scene.light, scene.camera.view, hit->positionView);
        const glm::vec3 lin = phong(N, V, L, obj.material, scene.light);
        for (int k = 0; k < 3; ++k) expected[k] = float(srgbEncode(lin[k]));
        c.maxNormalAngle = std::max(c.maxNormalAngle, angleDegrees(N, glm::vec3(gpuN)));
        ++c.compared;
      }
      const glm::vec3 got = pixelRgb(r.color, x, y);
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(double(got[k]) - double(expected[k]));
        c.maxColorError = std::max(c.maxColorError, e);
        if (e > 2.0) {
          ++c.failures;
          ADD_FAILURE() << "pixel (" << x << "," << y << ") channel " << k << ": GPU " << got[k]
                        << ", CPU " << expected[k];
        }
      }
    }
  return c;
}

struct OracleCase {
  const char* name;
  ShapeKind shape;
  BumpMethod method;
};

class Oracle : public GpuTest, public ::testing::WithParamInterface<OracleCase> {};

TEST_P(Oracle, GpuImageEqualsCpuPhongAtSampledPixels) {
  const OracleCase& p = GetParam();
  ProceduralSceneDesc desc{.shape = p.shape, .method = p.method};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.04f, .frequency = 2.0f};
  desc.normalMapSize = 256;
  desc.normalMapFormat = NormalMapFormat::Rgb16;  // so quantisation is not what is measured
  desc.sphere = {.radius = 1.0f, .segmentsU = 48, .segmentsV = 24};
  auto scene = makeProceduralScene(desc);
  ASSERT_TRUE(scene) << scene.error().message;
  // One mip level: the oracle samples level 0 bilinearly, as the sampler then must.
  scene->objects[0].material.normalMipmaps = false;
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = 128, .height = 128, .normalAov = true});
  ASSERT_TRUE(r) << r.error().message;

  Comparison c = compareWithOracle(*scene, *r, 3);
  RecordProperty("max_color_error", std::to_string(c.maxColorError));
  std::printf("[%s] compared %d lit + %d background pixels (%d silhouette skipped): max error %.2f/255, "
              "max normal angle %.4f deg\n",
              p.name, c.compared, c.background, c.skipped, c.maxColorError, c.maxNormalAngle);
  EXPECT_EQ(c.failures, 0);
  EXPECT_GT(c.compared, 400);   // the shape fills a good part of the image
  EXPECT_GT(c.background, 50);  // and the background is checked too
  EXPECT_LT(c.skipped, c.compared / 20);
  EXPECT_LT(c.maxNormalAngle, 0.1);
}

INSTANTIATE_TEST_SUITE_P(Shapes, Oracle,
                         ::testing::Values(OracleCase{"plane-flat", ShapeKind::Plane, BumpMethod::Flat},
                                           OracleCase{"sphere-flat", ShapeKind::Sphere, BumpMethod::Flat},
                                           OracleCase{"plane-normal-map", ShapeKind::Plane, BumpMethod::NormalMap},
                                           OracleCase{"sphere-normal-map", ShapeKind::Sphere, BumpMethod::NormalMap}),
                         [](const auto& tp) {
                           std::string n = tp.param.name;
                           for (char& ch : n) if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace wrinkle::test
