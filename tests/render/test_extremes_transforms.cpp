// The extremes suite, transforms: singular and extreme model matrices, the lecture's exam cases
// (the scaled square, the front side of ABCD), geometry far from the origin (docs/extremes.md).
#include <glm/gtc/matrix_transform.hpp>

#include "extremes.h"
#include "scene/procedural_scene.h"
#include "scene/shapes.h"

namespace wrinkle::test {
namespace {

constexpr int kSize = 96;

// The exam's matrix: glm::scale(0.5, 2, 0) applied to glm::translate(20, 10, 0).
glm::mat4 examMatrix() {
  return glm::scale(glm::mat4(1.0f), {0.5f, 2.0f, 0.0f}) *
         glm::translate(glm::mat4(1.0f), {20.0f, 10.0f, 0.0f});
}

TEST(NormalMatrix, TheExamMatrixMovesTheCornerAndHasNoInverse) {
  const glm::mat4 m = examMatrix();
  EXPECT_EQ(m * glm::vec4(2, 2, 0, 1), glm::vec4(11, 24, 0, 1));
  EXPECT_EQ(m * glm::vec4(0, 0, 0, 1), glm::vec4(10, 20, 0, 1));
  EXPECT_EQ(glm::determinant(glm::mat3(m)), 0.0f);
  // The square's normal (0, 0, 1) still has a direction: the square is flattened along its normal,
  // which keeps the square whole.
  const glm::vec3 n = normalMatrix(glm::mat3(m)) * glm::vec3(0, 0, 1);
  EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

// Where the inverse exists the cofactor matrix is a positive multiple of the inverse transpose
// (mirroring included: outward stays outward), and cof(M)(a x b) = (M a) x (M b) for any M.
TEST(NormalMatrix, IsTheInverseTransposeUpToAPositiveScale) {
  const glm::mat3 cases[] = {
      glm::mat3(glm::rotate(glm::mat4(1.0f), 0.7f, glm::normalize(glm::vec3(1, 2, 3)))) *
          glm::mat3(glm::scale(glm::mat4(1.0f), {3.0f, 0.5f, 1e-4f})),
      glm::mat3(glm::scale(glm::mat4(1.0f), {-1.0f, 1.0f, 1.0f})),
      glm::mat3(glm::vec3(1, 0.3f, 0), glm::vec3(0.2f, 1, -0.4f), glm::vec3(0.5f, 0, -2))};
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.8f, 0.5f));
  for (const glm::mat3& m : cases) {
    const glm::vec3 byInverse = glm::normalize(glm::transpose(glm::inverse(m)) * n);
    EXPECT_LT(angleDegrees(normalMatrix(m) * n, byInverse), 1e-3) << "det " << glm::determinant(m);
  }
  const glm::mat3 singular(glm::vec3(1, 2, 0), glm::vec3(2, 4, 0), glm::vec3(0, 1, 1));  // rank 2
  const glm::vec3 a(0.2f, 1.0f, -0.3f), b(1.0f, -0.5f, 0.7f);
  const glm::vec3 cross = glm::cross(singular * a, singular * b);
  EXPECT_LT(angleDegrees(normalMatrix(singular) * glm::cross(a, b), cross), 1e-3);
  EXPECT_EQ(normalMatrix(glm::mat3(glm::vec3(1, 0, 0), glm::vec3(2, 0, 0), glm::vec3(0))),
            glm::mat3(0.0f));
}

// The procedural plane (2 x 2, centred) moved to the exam's square (0,0)-(2,2), then by `model`.
Scene squareScene(BumpMethod method, const glm::mat4& model, glm::vec3 eye, glm::vec3 target) {
  ProceduralSceneDesc desc{.shape = ShapeKind::Plane, .method = method};
  desc.height = {.function = HeightFunction::Sines, .amplitude = 0.05f, .frequency = 2.0f};
  desc.normalMapSize = 256;
  auto scene = makeProceduralScene(desc);
  EXPECT_TRUE(scene) << scene.error().message;
  scene->objects[0].model = model * glm::translate(glm::mat4(1.0f), {1.0f, 1.0f, 0.0f});
  scene->camera = perspectiveCamera(eye, target, 45.0f, 1.0f, 0.05f, 100.0f);
  return std::move(*scene);
}

// The exact normal of the bumped plane at a hit, computed from the transformed tangents:
// N = (MV f~_v) x (MV f~_u), with f~_u = f_u + phi_u n (the definition of the surface's normal).
glm::vec3 exactSquareNormal(const Scene& scene, glm::vec2 uv, bool bumped) {
  const SceneObject& obj = scene.objects[0];
  const glm::mat3 mv = glm::mat3(scene.camera.view * obj.model);
  const SurfacePoint sp = evaluatePlane({}, uv);
  glm::vec3 fu = sp.dPdu, fv = sp.dPdv;
  if (bumped) {
    const HeightSample h = evaluateHeight(obj.material.height, uv);
    fu += h.dhdu * sp.normal;
    fv += h.dhdv * sp.normal;
  }
  return glm::normalize(glm::cross(mv * fv, mv * fu));
}

// Per covered pixel: the AOV against exactSquareNormal at the CPU ray's hit. Returns the worst
// angle.
double worstAgainstCpu(const Scene& scene, const RenderResult& r, bool bumped, int& compared) {
  double worst = 0;
  compared = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::vec4 n = pixelNormal(r.normals, x, y);
      if (n.w < 0.5f) continue;
      glm::vec3 origin, dir;
      pixelRay(scene.camera, x, y, kSize, kSize, origin, dir);
      const auto hit = intersect(scene.objects[0], scene.camera.view, origin, dir);
      if (!hit || hit->minBarycentric < 0.01f) continue;  // silhouette pixels
      worst =
          std::max(worst, angleDegrees(glm::vec3(n), exactSquareNormal(scene, hit->uv, bumped)));
      ++compared;
    }
  return worst;
}

// The exam's square under its singular matrix, from the front, obliquely and from behind. Its
// normals must be the square's own from every view (before: the view vector, right only when
// looking straight at it). The matrix flattens z, so the bumps (displacements along z) flatten
// too: the exact normal of the transformed bumped square is +Z, which the cofactor gives (it keeps
// only N's z). Bounds: flat and exact against the CPU's normal (MV f~_v) x (MV f~_u) within 0.05
// deg (fp32 rounding of a unit vector is 1e-5 deg; the CPU's hit and the rasterizer's uv agree to
// float rounding); blinn-analytic is exact on a plane (0.05 deg). A normal map tilts within the
// orthonormal frame (M T, N x M T, cof(M) N), which z does not enter: it draws exactly what the
// same square under scale(0.5, 2, 1), which has an inverse, draws (0.01 deg: only the normal
// matrix's scale differs, and the shaders normalize).
TEST_F(GpuTest, ExtremesExamSquareUnderItsSingularMatrix) {
  const glm::vec3 centre(10.5f, 22.0f, 0.0f);
  const glm::vec3 eyes[] = {centre + glm::vec3(0, 0, 7), centre + glm::vec3(4, 1, 4),
                            centre + glm::vec3(-3, -3, 3), centre + glm::vec3(0.5f, 5, 1.5f)};
  for (const glm::vec3& eye : eyes) {
    const RenderResult exact =
        renderAov(squareScene(BumpMethod::Exact, examMatrix(), eye, centre), kSize);
    const glm::mat4 invertible = glm::scale(glm::mat4(1.0f), {0.5f, 2.0f, 1.0f}) *
                                 glm::translate(glm::mat4(1.0f), {20.0f, 10.0f, 0.0f});
    const RenderResult normalMapInvertible =
        renderAov(squareScene(BumpMethod::NormalMap, invertible, eye, centre), kSize);
    for (BumpMethod method :
         {BumpMethod::Flat, BumpMethod::Exact, BumpMethod::BlinnAnalytic, BumpMethod::NormalMap}) {
      const Scene scene = squareScene(method, examMatrix(), eye, centre);
      const RenderResult r = renderAov(scene, kSize);
      const std::string what = std::string(bumpMethodName(method)) + " from (" +
                               std::to_string(eye.x) + ", " + std::to_string(eye.y) + ", " +
                               std::to_string(eye.z) + ")";
      expectSound(r, what);
      int compared = 0;
      if (method == BumpMethod::Flat || method == BumpMethod::Exact) {
        const double worst = worstAgainstCpu(scene, r, method == BumpMethod::Exact, compared);
        std::printf("exam square, %s: %d pixels, worst %.5f deg off the CPU's exact normal\n",
                    what.c_str(), compared, worst);
        EXPECT_GT(compared, 100) << what;
        EXPECT_LT(worst, 0.05) << what;
      } else {
        const bool map = method == BumpMethod::NormalMap;
        const AngleStats s = aovAngles(r, map ? normalMapInvertible : exact);
        std::printf("exam square, %s: %d pixels, mean %.4f max %.4f deg off %s\n", what.c_str(),
                    s.pixels, s.mean, s.max, map ? "the invertible matrix's" : "exact");
        EXPECT_GT(s.pixels, 100) << what;
        EXPECT_LT(s.max, map ? 0.01 : 0.05) << what;
      }
    }
  }
  // det = 0 is unmirrored: the front stays +Z, so from behind a single-sided square is culled.
  const RenderResult back = renderAov(
      squareScene(BumpMethod::Flat, examMatrix(), centre - glm::vec3(0, 0, 7), centre), kSize);
  expectSound(back, "from behind");
  EXPECT_EQ(checkAov(back.normals).covered, 0);
}

// Flattened edge-on: a square scaled to a line covers nothing; a sphere scaled to a disk keeps
// the normals of what faces the viewer (+Z exactly: the cofactor of diag(1, 1, 0) keeps only n_z),
// and the rim, where n_z = 0, would get the shaders' fallback, never NaN. Bound: exact 0.01 deg;
// flat 0.1 deg, as the interpolated normal cancels towards the rim (vertex n_z of both signs): its
// length falls to 1e-4 of the vertices' and float's 1e-7 rounding of the terms becomes 6e-4 rad.
TEST_F(GpuTest, ExtremesFlattenedEdgeOn) {
  const glm::mat4 toLine = glm::scale(glm::mat4(1.0f), {1.0f, 0.0f, 1.0f});
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::Exact, BumpMethod::NormalMap}) {
    const RenderResult line = renderAov(squareScene(method, toLine, {1, 3, 4}, {1, 0, 1}), kSize);
    expectSound(line, "square to a line");
    EXPECT_EQ(checkAov(line.normals).covered, 0);
  }
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::Exact}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = method};
    desc.height.amplitude = 0.0f;
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene);
    scene->objects[0].model = glm::scale(glm::mat4(1.0f), {1.0f, 1.0f, 0.0f});
    scene->camera = perspectiveCamera({0.8f, 0.6f, 3.0f}, {0, 0, 0}, 45.0f, 1.0f);
    const RenderResult r = renderAov(*scene, kSize);
    expectSound(r, "sphere to a disk");
    const glm::vec3 expected = glm::mat3(scene->camera.view) * glm::vec3(0, 0, 1);
    double worst = 0;
    int covered = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x)
        if (const glm::vec4 n = pixelNormal(r.normals, x, y); n.w > 0.5f) {
          worst = std::max(worst, angleDegrees(glm::vec3(n), expected));
          ++covered;
        }
    std::printf("sphere flattened to a disk, %s: %d pixels, worst %.5f deg off +Z\n",
                bumpMethodName(method), covered, worst);
    EXPECT_GT(covered, 1000);
    EXPECT_LT(worst, method == BumpMethod::Flat ? 0.1 : 0.01);
  }
}

// Non-uniform scale 1:1e4 (a pancake ellipsoid): the exact method's normal against the ellipsoid's
// gradient M^-T p at the CPU hit's uv. Bound 0.05 deg at the 99th percentile (as the exam square);
// the max is looser where the normal turns through 90 deg across a sliver of 1e-4 at the rim.
TEST_F(GpuTest, ExtremesNonUniformScaleTo1e4) {
  const glm::vec3 scale(1.5f, 1.5f, 1.5e-4f);
  for (BumpMethod method : {BumpMethod::Flat, BumpMethod::Exact, BumpMethod::NormalMap}) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = method};
    desc.height.amplitude = 0.0f;
    desc.normalMapSize = 64;
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene);
    scene->objects[0].model = glm::scale(glm::mat4(1.0f), scale);
    scene->camera = perspectiveCamera({1.0f, 2.0f, 3.0f}, {0, 0, 0}, 45.0f, 1.0f);
    const RenderResult r = renderAov(*scene, kSize);
    expectSound(r, std::string("pancake, ") + bumpMethodName(method));
    std::vector<double> angles;
    for (int y = 0; y < kSize; ++y)
      for (int x = 0; x < kSize; ++x) {
        const glm::vec4 n = pixelNormal(r.normals, x, y);
        if (n.w < 0.5f) continue;
        glm::vec3 origin, dir;
        pixelRay(scene->camera, x, y, kSize, kSize, origin, dir);
        const auto hit = intersect(scene->objects[0], scene->camera.view, origin, dir);
        if (!hit) continue;
        const glm::vec3 p = evaluateSphere({}, hit->uv).position;
        angles.push_back(angleDegrees(glm::vec3(n), glm::mat3(scene->camera.view) * (p / scale)));
      }
    ASSERT_GT(angles.size(), 1000u);
    std::sort(angles.begin(), angles.end());
    std::printf("pancake 1:1e4, %s: %zu pixels, p99 %.5f max %.4f deg off the ellipsoid's normal\n",
                bumpMethodName(method), angles.size(), angles[angles.size() * 99 / 100],
                angles.back());
    // normal-map: the flat texel (128, 128, 255) is 0.32 deg off +Z, within its 8-bit bound 0.78
    // deg.
    EXPECT_LT(angles[angles.size() * 99 / 100], method == BumpMethod::NormalMap ? 0.78 : 0.05);
  }
}

// The exam's polygon ABCD: its front is the side from which A -> B -> C -> D runs
// counter-clockwise, the side its normal (B - A) x (C - A) points to (mesh_data.h: wrinkle's and
// glTF's convention).
struct Polygon {
  glm::vec3 a{0, 1, 0}, b{0, 1, 1}, c{0, 0, 1}, d{0, 0, 0};
  glm::vec3 normal() const { return glm::cross(b - a, c - a); }
  // Seen from `eye`: the signed area of the vertex order projected on a plane facing the eye
  // (Newell's formula on the polygon against the direction towards the eye): > 0 counter-clockwise.
  float orientationSeenFrom(glm::vec3 eye) const {
    const glm::vec3 p[4] = {a, b, c, d};
    glm::vec3 newell(0.0f);
    for (int i = 0; i < 4; ++i) newell += glm::cross(p[i], p[(i + 1) % 4]);
    return glm::dot(newell, eye - (a + c) * 0.5f);
  }
  bool behind(glm::vec3 point) const { return glm::dot(normal(), point - a) < 0.0f; }
};

Scene polygonScene(const Polygon& poly, glm::vec3 eye, bool doubleSided) {
  Scene scene;
  SceneObject obj{.name = "ABCD"};
  obj.mesh.positions = {poly.a, poly.b, poly.c, poly.d};
  obj.mesh.normals.assign(4, glm::normalize(poly.normal()));
  obj.mesh.indices = {0, 1, 2, 0, 2, 3};
  obj.material.doubleSided = doubleSided;
  scene.objects.push_back(std::move(obj));
  scene.camera = perspectiveCamera(eye, (poly.a + poly.c) * 0.5f, 50.0f, 1.0f);
  return scene;
}

// Algebra and engine agree: from P = (-2, 0.3, 0.6) the polygon runs clockwise, P is behind it, a
// single-sided draw culls it, and a double-sided one draws it with gl_FrontFacing false (its
// normal flipped towards P). From Q = (2, 0.5, 0.4), on the other side, all of it the other way.
TEST_F(GpuTest, ExtremesExamPolygonAbcdFrontSide) {
  const Polygon poly;
  EXPECT_EQ(poly.normal(), glm::vec3(1, 0, 0));  // the front faces +X
  const glm::vec3 p(-2.0f, 0.3f, 0.6f), q(2.0f, 0.5f, 0.4f);
  EXPECT_TRUE(poly.behind(p));
  EXPECT_FALSE(poly.behind(q));
  EXPECT_LT(poly.orientationSeenFrom(p), 0.0f);  // clockwise from P
  EXPECT_GT(poly.orientationSeenFrom(q), 0.0f);  // counter-clockwise from Q
  for (const glm::vec3& eye : {p, q}) {
    const bool front = poly.orientationSeenFrom(eye) > 0.0f;
    const RenderResult single = renderAov(polygonScene(poly, eye, false), 64);
    const RenderResult both = renderAov(polygonScene(poly, eye, true), 64);
    expectSound(single, "ABCD single-sided");
    expectSound(both, "ABCD double-sided");
    EXPECT_EQ(checkAov(single.normals).covered > 0, front) << "culling seen from " << eye.x;
    EXPECT_GT(checkAov(both.normals).covered, 500);
    // The drawn normal faces the eye either way: +n from the front, -n (gl_FrontFacing false)
    // behind.
    const Scene scene = polygonScene(poly, eye, true);
    const glm::vec3 facing =
        glm::mat3(scene.camera.view) * (front ? poly.normal() : -poly.normal());
    const glm::vec4 centre = pixelNormal(both.normals, 32, 32);
    EXPECT_LT(angleDegrees(glm::vec3(centre), facing), 1e-3)
        << "gl_FrontFacing seen from " << eye.x;
  }
}

// Geometry 1e6 units from the origin, camera beside it. Object-space positions stay small (exact
// shape); what float loses is where the camera sits: the view matrix's translation -R eye holds
// terms of 1e6 rounded to ulp(1e6) = 0.0625, and so the whole object shifts by up to about
// sqrt(3) * 0.0625 / 2 = 0.054 units against the camera, rigidly. At 3.2 units away and 96 px over
// 40 deg that is under 2.3 px; normals are unchanged by the shift, only which pixel shows which.
// So: coverage within the rim pixels of the shift, and the normals on average within the angle
// the sphere's normal turns over that shift (2 deg per pixel at the centre of the view: 0.9 px
// is 1.8 deg, bound 2 deg; single rim pixels, where the normal turns fastest, differ by more).
TEST_F(GpuTest, ExtremesGeometryFarFromTheOrigin) {
  const glm::vec3 far(1e6f, 1e6f, 1e6f), eye(0.0f, 0.375f, 3.25f);  // offsets exact in float at 1e6
  RenderResult r[2];
  for (int i = 0; i < 2; ++i) {
    ProceduralSceneDesc desc{.shape = ShapeKind::Sphere, .method = BumpMethod::Exact};
    auto scene = makeProceduralScene(desc);
    ASSERT_TRUE(scene);
    const glm::vec3 origin = i == 0 ? glm::vec3(0.0f) : far;
    scene->objects[0].model = glm::translate(glm::mat4(1.0f), origin);
    scene->light.position += origin;
    scene->camera = perspectiveCamera(origin + eye, origin, 40.0f, 1.0f);
    r[i] = renderAov(*scene, kSize);
    expectSound(r[i], i == 0 ? "at the origin" : "at 1e6");
  }
  const AovCheck near = checkAov(r[0].normals), away = checkAov(r[1].normals);
  const AngleStats s = aovAngles(r[0], r[1]);
  std::printf(
      "sphere at 1e6: %d vs %d pixels covered, mean %.4f max %.4f deg off the same view at the "
      "origin\n",
      away.covered, near.covered, s.mean, s.max);
  EXPECT_LT(std::abs(away.covered - near.covered),
            2 * 3 * 70);  // ~2.3 px of a ~70 px wide disk's rim
  EXPECT_LT(s.mean, 2.0);
}

}  // namespace
}  // namespace wrinkle::test
