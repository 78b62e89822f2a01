// The frame that decodes a normal map must be the frame it was baked in. On the Khronos
// NormalTangent models every normal-mapped cell stands beside a cell of real geometry of the same
// shape: rendered face-on (orthographic) with the eye-space normal AOV, the two must match.
#include <cstdio>
#include <memory>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "cells.h"
#include "gltf/import.h"
#include "gpu_test.h"
#include "oracle.h"
#include "scene/procedural_scene.h"
#include "render/renderer.h"

namespace wrinkle::test {
namespace {

const std::string kAssets = WRINKLE_ASSETS_DIR "/gltf/";
const std::string kTangentTest = kAssets + "NormalTangentTest/glTF/NormalTangentTest.gltf";
const std::string kMirrorTest = kAssets + "NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf";
constexpr int kSize = 800;
constexpr double kBoundDegrees = 2.0;

// An orthographic camera looking at the scene's world bounds from direction `from` (unit).
Camera faceOn(const Scene& scene, glm::vec3 from) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const SceneObject& o : scene.objects)
    for (const glm::vec3& p : o.mesh.positions) {
      const glm::vec3 w = glm::vec3(o.model * glm::vec4(p, 1.0f));
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
  const glm::vec3 centre = 0.5f * (lo + hi), extent = hi - lo;
  const float half = 0.52f * std::max(extent.x, extent.y);
  return orthographicCamera(centre + from * 10.0f, centre, half, 1.0f, 1.0f, 20.0f);
}

struct CellPair {
  Cell mapped, reference;
  double meanDegrees;
};

struct Measured {
  int geometryCells = 0;
  std::vector<CellPair> pairs;           // each normal-mapped cell against its geometry cell
  std::vector<CellPair> mirrorPairs;     // mirrored cells against the unmirrored one of their group
  int faceAway = 0, covered = 0;         // shading normals facing away from the viewer
};

// Renders `file` face-on from `from` with its normal maps and again with geometric normals only;
// geometry cells are the ones whose geometric normals spread (a dome or a bowl); each other cell
// is compared with the nearest geometry cell before it in its row (to its left seen from the front),
// and after the first mapped cell of a group, with that one too.
enum class Side { Front, Back };  // from the back, the layout is mirrored: geometry on the right

Measured measure(const std::string& file, glm::vec3 from, Side side, const GltfLoadOptions& options,
                 bool dropHandedness = false) {
  Measured m;
  auto scene = loadGltf(file, options);
  EXPECT_TRUE(scene) << scene.error().message;
  if (!scene) return m;
  // The classic bug the mirror test exists for: TANGENT read without its w (handedness).
  if (dropHandedness)
    for (SceneObject& o : scene->objects)
      for (glm::vec4& t : o.mesh.tangents) t.w = 1.0f;
  scene->camera = faceOn(*scene, from);
  auto mapped = renderOffscreen(gpu(), compiler(), *scene, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(mapped) << mapped.error().message;
  Scene flatScene = *scene;
  for (SceneObject& o : flatScene.objects) o.material.method = BumpMethod::Flat;
  auto flat = renderOffscreen(gpu(), compiler(), flatScene, {.width = kSize, .height = kSize, .normalAov = true});
  EXPECT_TRUE(flat) << flat.error().message;
  if (!mapped || !flat) return m;

  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 n = pixelNormal(mapped->normals, x, y);
      if (n.w < 0.5f) continue;
      ++m.covered;
      if (n.z <= 0.0f) ++m.faceAway;  // orthographic: the viewer is along +z in eye space
    }

  std::vector<Cell> cells = findCells(mapped->normals, kSize / 40);
  if (side == Side::Back) {  // walk each row right to left
    for (std::size_t a = 0; a < cells.size();) {
      std::size_t b = a;
      while (b < cells.size() && std::abs(cells[b].centre().y - cells[a].centre().y) <= 0.5f * float(cells[a].height())) ++b;
      std::reverse(cells.begin() + std::ptrdiff_t(a), cells.begin() + std::ptrdiff_t(b));
      a = b;
    }
  }
  const Cell* geometry = nullptr;
  const Cell* firstMapped = nullptr;
  float rowY = -1e9f;
  for (const Cell& c : cells) {
    if (std::abs(c.centre().y - rowY) > 0.5f * float(c.height())) {  // a new row
      rowY = c.centre().y;
      geometry = firstMapped = nullptr;
    }
    if (normalSpreadDegrees(flat->normals, c) > 10.0) {
      geometry = &c;
      firstMapped = nullptr;
      ++m.geometryCells;
      continue;
    }
    if (!geometry) continue;  // a mapped cell with no geometry to its left in the row
    m.pairs.push_back({c, *geometry, meanAngleDegrees(mapped->normals, c, *geometry)});
    if (!firstMapped) firstMapped = &c;
    else m.mirrorPairs.push_back({c, *firstMapped, meanAngleDegrees(mapped->normals, c, *firstMapped)});
  }
  return m;
}

void print(const char* what, const Measured& m) {
  std::printf("%s: %d geometry cells, %zu mapped cells; per cell mean angle to geometry (deg):", what,
              m.geometryCells, m.pairs.size());
  for (std::size_t i = 0; i < m.pairs.size(); ++i) std::printf("%s%.2f", i % 8 ? " " : "\n   ", m.pairs[i].meanDegrees);
  if (!m.mirrorPairs.empty()) {
    std::printf("\n  mirrored against unmirrored:");
    for (std::size_t i = 0; i < m.mirrorPairs.size(); ++i)
      std::printf("%s%.2f", i % 8 ? " " : "\n   ", m.mirrorPairs[i].meanDegrees);
  }
  std::printf("\n");
}

int countAbove(const std::vector<CellPair>& pairs, double bound) {
  int n = 0;
  for (const CellPair& p : pairs) n += p.meanDegrees > bound;
  return n;
}

class GltfFrames : public GpuTest {};

// NormalTangentTest's root node turns the model 180 degrees about Y: its front faces -Z.
TEST_F(GltfFrames, GeneratedTangentsMatchGeometryOnNormalTangentTest) {
  const Measured m = measure(kTangentTest, {0, 0, -1}, Side::Front, {});
  print("NormalTangentTest front", m);
  EXPECT_EQ(m.geometryCells, 15);
  EXPECT_EQ(m.pairs.size(), 15u);
  EXPECT_EQ(countAbove(m.pairs, kBoundDegrees), 0);
  EXPECT_EQ(m.faceAway, 0);
}

TEST_F(GltfFrames, BackOfNormalTangentTestFacesTheViewerAndItsBowlsMatchTheirGeometry) {
  const Measured m = measure(kTangentTest, {0, 0, 1}, Side::Back, {});
  print("NormalTangentTest back", m);
  EXPECT_GT(m.covered, kSize * kSize / 4);
  EXPECT_EQ(m.faceAway, 0);
  EXPECT_EQ(m.pairs.size(), 15u);
  EXPECT_EQ(countAbove(m.pairs, kBoundDegrees), 0);
}

TEST_F(GltfFrames, SuppliedTangentsMatchGeometryAndMirroredColumnsMatchOnMirrorTest) {
  const Measured m = measure(kMirrorTest, {0, 0, 1}, Side::Front, {});
  print("NormalTangentMirrorTest front", m);
  EXPECT_GE(m.pairs.size(), 15u);
  EXPECT_GE(m.mirrorPairs.size(), 10u);
  EXPECT_EQ(countAbove(m.pairs, kBoundDegrees), 0);
  EXPECT_EQ(countAbove(m.mirrorPairs, kBoundDegrees), 0);
  EXPECT_EQ(m.faceAway, 0);
}

// The same measurement must be able to fail: a flipped green channel breaks both models.
TEST_F(GltfFrames, FlippedGreenFailsBothModels) {
  const Measured t = measure(kTangentTest, {0, 0, -1}, Side::Front, {.flipNormalMapGreen = true});
  const Measured m = measure(kMirrorTest, {0, 0, 1}, Side::Front, {.flipNormalMapGreen = true});
  print("NormalTangentTest, green flipped", t);
  print("NormalTangentMirrorTest, green flipped", m);
  EXPECT_EQ(countAbove(t.pairs, kBoundDegrees), int(t.pairs.size()));
  EXPECT_EQ(countAbove(m.pairs, kBoundDegrees), int(m.pairs.size()));
}

// The mirror test's supplied tangents are MikkTSpace's: replacing them with wrinkle's generated
// ones gives the same figures (a check of the generator on a real asset). Dropping the handedness
// (w = +1 everywhere, TANGENT read as a vec3) must break exactly the mirrored cells.
TEST_F(GltfFrames, MirroredCellsNeedTheSuppliedHandedness) {
  const Measured supplied = measure(kMirrorTest, {0, 0, 1}, Side::Front, {});
  const Measured generated = measure(kMirrorTest, {0, 0, 1}, Side::Front, {.ignoreSuppliedTangents = true});
  const Measured dropped = measure(kMirrorTest, {0, 0, 1}, Side::Front, {}, /*dropHandedness=*/true);
  print("NormalTangentMirrorTest, tangents generated instead of supplied", generated);
  print("NormalTangentMirrorTest, handedness dropped", dropped);
  ASSERT_EQ(generated.pairs.size(), supplied.pairs.size());
  for (std::size_t i = 0; i < supplied.pairs.size(); ++i)
    EXPECT_NEAR(generated.pairs[i].meanDegrees, supplied.pairs[i].meanDegrees, 0.05) << "cell " << i;
  // Each row's groups are geometry, normal, V mirror, U mirror: the normal cells stay right, the
  // mirrored ones (two per group) go wrong.
  ASSERT_EQ(dropped.pairs.size(), supplied.pairs.size());
  int mirroredWrong = 0, unmirroredWrong = 0;
  for (std::size_t i = 0; i < dropped.pairs.size(); ++i)
    (i % 3 == 0 ? unmirroredWrong : mirroredWrong) += dropped.pairs[i].meanDegrees > kBoundDegrees;
  EXPECT_EQ(unmirroredWrong, 0);
  EXPECT_EQ(mirroredWrong, int(2 * dropped.pairs.size() / 3));
}

}  // namespace
}  // namespace wrinkle::test

namespace wrinkle::test {
namespace {

// Non-uniform scale: N must move by the inverse transpose of the model-view, T by the model-view.
// A sphere with a 16-bit flat normal map (so the shading normal is the decoded frame's N) scaled
// by (1, 10, 0.1): every covered pixel's shading normal equals the analytic normal of the scaled
// surface, normalize(M^-T p) for the unit-sphere point p under the pixel.
TEST_F(GltfFrames, NonUniformScaleKeepsShadingNormalsOnTheScaledSurface) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = BumpMethod::NormalMap};
  desc.sphere = {.radius = 1.0f, .segmentsU = 256, .segmentsV = 128};
  auto scene = makeProceduralScene(desc);
  ASSERT_TRUE(scene);
  SceneObject& obj = scene->objects[0];
  obj.material.normalMap = std::make_shared<ImageData>(constantNormalMap(4, 4, {32768, 32768, 65535}, NormalMapFormat::Rgb16));
  obj.material.normalMapFormat = VK_FORMAT_R16G16B16A16_UNORM;
  obj.model = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 10.0f, 0.1f));
  // Look from an oblique direction so the thin axis shows its slopes.
  scene->camera = orthographicCamera({4.0f, 3.0f, 6.0f}, {0, 0, 0}, 10.5f, 1.0f, 0.5f, 30.0f);
  const int size = 384;
  auto r = renderOffscreen(gpu(), compiler(), *scene, {.width = size, .height = size, .normalAov = true});
  ASSERT_TRUE(r) << r.error().message;

  const glm::mat4 mv = scene->camera.view * obj.model;
  const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(mv)));
  const glm::mat4 toObject = glm::inverse(mv);
  double sum = 0, worst = 0;
  int n = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const glm::vec4 got = pixelNormal(r->normals, x, y);
      if (got.w < 0.5f) continue;
      glm::vec3 origin, dir;
      pixelRay(scene->camera, x, y, size, size, origin, dir);
      auto hit = intersect(obj, scene->camera.view, origin, dir);
      if (!hit) continue;
      const glm::vec3 p = glm::normalize(glm::vec3(toObject * glm::vec4(hit->positionView, 1.0f)));
      const glm::vec3 exact = glm::normalize(normalMatrix * p);  // unit sphere: n = p
      const double a = angleDegrees(glm::vec3(got), exact);
      sum += a, worst = std::max(worst, a), ++n;
    }
  ASSERT_GT(n, 1000);
  std::printf("non-uniform scale (1, 10, 0.1): %d pixels, mean %.3f deg, max %.3f deg\n", n, sum / n, worst);
  EXPECT_LE(sum / n, 0.5);
}

}  // namespace
}  // namespace wrinkle::test
