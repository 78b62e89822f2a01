// Procedural shapes: the tessellation agrees with the exact surface, and the frame follows the glTF
// conventions of mesh_data.h (checked geometrically, not against stored numbers).
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "scene/procedural_scene.h"
#include "scene/shapes.h"

namespace wrinkle {
namespace {

using Evaluate = std::function<SurfacePoint(glm::vec2)>;

constexpr float kPi = std::numbers::pi_v<float>;

void expectNear(glm::vec3 actual, glm::vec3 expected, float tolerance, const char* what, int i) {
  EXPECT_LE(glm::length(actual - expected), tolerance)
      << what << " of vertex/sample " << i << ": (" << actual.x << ", " << actual.y << ", "
      << actual.z << ") vs (" << expected.x << ", " << expected.y << ", " << expected.z << ")";
}

bool finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// Vertex attributes equal the exact surface at the vertex uv, and every frame is unit and
// orthonormal with w = +1.
void expectMeshMatches(const MeshData& mesh, const Evaluate& evaluate) {
  ASSERT_EQ(mesh.normals.size(), mesh.vertexCount());
  ASSERT_EQ(mesh.uvs.size(), mesh.vertexCount());
  ASSERT_EQ(mesh.tangents.size(), mesh.vertexCount());
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    const int n = static_cast<int>(i);
    const SurfacePoint p = evaluate(mesh.uvs[i]);
    expectNear(mesh.positions[i], p.position, 1e-6f, "position", n);
    expectNear(mesh.normals[i], p.normal, 1e-6f, "normal", n);
    expectNear(glm::vec3(mesh.tangents[i]), glm::vec3(p.tangent), 1e-6f, "tangent", n);
    EXPECT_EQ(mesh.tangents[i].w, 1.0f) << "vertex " << i;
    EXPECT_NEAR(glm::length(mesh.normals[i]), 1.0f, 1e-6f) << "vertex " << i;
    EXPECT_NEAR(glm::length(glm::vec3(mesh.tangents[i])), 1.0f, 1e-6f) << "vertex " << i;
    EXPECT_NEAR(glm::dot(mesh.normals[i], glm::vec3(mesh.tangents[i])), 0.0f, 1e-6f)
        << "vertex " << i;
  }
}

// Front faces are counter-clockwise seen from the side the normal points to: the geometric normal
// of every triangle agrees with the surface normal at its centroid. No triangle may be degenerate.
void expectCounterClockwise(const MeshData& mesh, const Evaluate& evaluate) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  ASSERT_GT(mesh.triangleCount(), 0u);
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1],
                        c = mesh.indices[3 * t + 2];
    ASSERT_LT(std::max({a, b, c}), mesh.vertexCount());
    const glm::vec3 p0 = mesh.positions[a], p1 = mesh.positions[b], p2 = mesh.positions[c];
    const glm::vec2 centroid = (mesh.uvs[a] + mesh.uvs[b] + mesh.uvs[c]) / 3.0f;
    const glm::vec3 n = evaluate(centroid).normal;
    const glm::vec3 g = glm::cross(p1 - p0, p2 - p0);
    EXPECT_GT(glm::dot(g, n), 1e-3f * glm::length(p1 - p0) * glm::length(p2 - p0))
        << "triangle " << t << " (" << a << ", " << b << ", " << c << ")";
    const glm::vec2 du = mesh.uvs[b] - mesh.uvs[a], dv = mesh.uvs[c] - mesh.uvs[a];
    EXPECT_NE(du.x * dv.y - du.y * dv.x, 0.0f) << "triangle " << t << " has zero uv area";
  }
}

// The bitangent cross(N, T) * w is image-up, i.e. along -dP/dv; dP/du, dP/dv are the derivatives
// of the position (central differences); the normal is normalize(dP/dv x dP/du) where that exists.
void expectFrameConsistent(const Evaluate& evaluate, float vMin, float vMax, float fdTolerance) {
  std::mt19937 rng(1978);
  std::uniform_real_distribution<float> uDist(0.0f, 1.0f), vDist(vMin, vMax);
  constexpr float kEps = 1e-3f;
  for (int i = 0; i < 500; ++i) {
    const glm::vec2 uv(uDist(rng), vDist(rng));
    const SurfacePoint p = evaluate(uv);
    const glm::vec3 t(p.tangent);
    const glm::vec3 bitangent = p.tangent.w * glm::cross(p.normal, t);
    EXPECT_GT(glm::dot(bitangent, -glm::normalize(p.dPdv)), 0.999f) << "sample " << i;
    EXPECT_GT(glm::dot(t, glm::normalize(p.dPdu)), 0.999f) << "sample " << i;

    const glm::vec3 fdU =
        (evaluate(uv + glm::vec2(kEps, 0)).position - evaluate(uv - glm::vec2(kEps, 0)).position) /
        (2 * kEps);
    const glm::vec3 fdV =
        (evaluate(uv + glm::vec2(0, kEps)).position - evaluate(uv - glm::vec2(0, kEps)).position) /
        (2 * kEps);
    expectNear(p.dPdu, fdU, fdTolerance, "dPdu", i);
    expectNear(p.dPdv, fdV, fdTolerance, "dPdv", i);
    expectNear(p.normal, glm::normalize(glm::cross(p.dPdv, p.dPdu)), 1e-5f, "normal", i);
  }
}

TEST(PlaneTest, CornersAndNormalFollowGltfLayout) {
  const PlaneDesc desc{.width = 3.0f, .height = 1.5f};
  const SurfacePoint topLeft = evaluatePlane(desc, {0.0f, 0.0f});
  expectNear(topLeft.position, {-1.5f, 0.75f, 0.0f}, 0.0f, "top-left", 0);
  expectNear(evaluatePlane(desc, {1.0f, 1.0f}).position, {1.5f, -0.75f, 0.0f}, 0.0f, "bottom-right",
             0);
  EXPECT_EQ(topLeft.normal, glm::vec3(0, 0, 1));

  const MeshData mesh = makePlane(desc, true);
  ASSERT_EQ(mesh.vertexCount(), 4u);
  bool found = false;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    if (mesh.uvs[i] == glm::vec2(0.0f, 0.0f)) {
      found = true;
      expectNear(mesh.positions[i], {-1.5f, 0.75f, 0.0f}, 0.0f, "mesh top-left", int(i));
    }
    EXPECT_EQ(mesh.normals[i], glm::vec3(0, 0, 1));
  }
  EXPECT_TRUE(found) << "no vertex at uv (0, 0)";
}

TEST(PlaneTest, MeshMatchesExactSurface) {
  const PlaneDesc desc{.width = 3.0f, .height = 1.5f, .segmentsU = 5, .segmentsV = 3};
  const MeshData mesh = makePlane(desc, true);
  EXPECT_EQ(mesh.vertexCount(), 6u * 4u);
  EXPECT_EQ(mesh.triangleCount(), 2u * 5u * 3u);
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluatePlane(desc, uv); };
  expectMeshMatches(mesh, evaluate);
  expectCounterClockwise(mesh, evaluate);
  expectFrameConsistent(evaluate, 0.0f, 1.0f, 1e-3f);
}

TEST(PlaneTest, UvScaleRepeatsTextureOnly) {
  const PlaneDesc desc{
      .width = 2.0f, .height = 4.0f, .segmentsU = 2, .segmentsV = 2, .uvScale = 3.0f};
  const MeshData scaled = makePlane(desc, false);
  const MeshData plain =
      makePlane({.width = 2.0f, .height = 4.0f, .segmentsU = 2, .segmentsV = 2}, false);
  EXPECT_TRUE(scaled.tangents.empty());
  ASSERT_EQ(scaled.vertexCount(), plain.vertexCount());
  float maxUv = 0.0f;
  for (std::size_t i = 0; i < scaled.vertexCount(); ++i) {
    EXPECT_EQ(scaled.positions[i], plain.positions[i]);
    EXPECT_EQ(scaled.uvs[i], plain.uvs[i] * 3.0f);
    maxUv = std::max({maxUv, scaled.uvs[i].x, scaled.uvs[i].y});
  }
  EXPECT_EQ(maxUv, 3.0f);
}

TEST(SphereTest, MeshMatchesExactSurface) {
  const SphereDesc desc{.radius = 1.5f, .segmentsU = 24, .segmentsV = 12};
  const MeshData mesh = makeSphere(desc, true);
  // Two pole rows of segmentsU vertices, segmentsV - 1 rings of segmentsU + 1 (the seam doubled).
  EXPECT_EQ(mesh.vertexCount(), 2u * 24u + 11u * 25u);
  EXPECT_EQ(mesh.triangleCount(), 2u * 24u + 2u * 24u * 10u);
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluateSphere(desc, uv); };
  expectMeshMatches(mesh, evaluate);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    EXPECT_NEAR(glm::length(mesh.positions[i]), 1.5f, 1e-6f) << "vertex " << i;
  }
}

bool sameBits(const SurfacePoint& a, const SurfacePoint& b) {
  const glm::vec3 fa[] = {a.position,           a.dPdu, a.dPdv, a.normal,
                          glm::vec3(a.tangent), a.dNdu, a.dNdv};
  const glm::vec3 fb[] = {b.position,           b.dPdu, b.dPdv, b.normal,
                          glm::vec3(b.tangent), b.dNdu, b.dNdv};
  return std::memcmp(fa, fb, sizeof fa) == 0 &&
         std::memcmp(&a.tangent.w, &b.tangent.w, sizeof(float)) == 0;
}

// SphereRows (a mesh's rows) gives evaluateSphere's numbers bit for bit, poles and seam included.
TEST(SphereTest, RowsAreTheExactSurfaceBitForBit) {
  const SphereDesc desc{.radius = 1.3f};
  std::vector<float> us = {0.0f, 1.0f, 0.5f, 0.25f, 1.0f / 3.0f, 0.999f};
  for (int i = 0; i < 50; ++i) us.push_back(static_cast<float>((i + 0.5) / 50));
  const SphereRows rows(desc, us);
  std::vector<SurfacePoint> out(us.size());
  int differ = 0;
  for (float v : {0.0f, 1.0f, 0.5f, 1.0f / 7.0f, 0.01f, 0.99f, 0.7f}) {
    rows.row(v, out.data());
    for (std::size_t i = 0; i < us.size(); ++i)
      differ += sameBits(out[i], evaluateSphere(desc, {us[i], v})) ? 0 : 1;
  }
  EXPECT_EQ(differ, 0);
  // And the mesh, whose vertices come from it.
  const SphereDesc meshDesc{.radius = 0.8f, .segmentsU = 40, .segmentsV = 20};
  const MeshData mesh = makeSphere(meshDesc, true);
  differ = 0;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    const SurfacePoint p = evaluateSphere(meshDesc, mesh.uvs[i]);
    differ += std::memcmp(&mesh.positions[i], &p.position, sizeof(glm::vec3)) == 0 &&
                      std::memcmp(&mesh.normals[i], &p.normal, sizeof(glm::vec3)) == 0 &&
                      std::memcmp(&mesh.tangents[i], &p.tangent, sizeof(glm::vec4)) == 0
                  ? 0
                  : 1;
  }
  EXPECT_EQ(differ, 0);
}

TEST(SphereTest, WindingIsCounterClockwiseFromOutside) {
  const SphereDesc desc{.radius = 0.5f, .segmentsU = 16, .segmentsV = 8};
  const MeshData mesh = makeSphere(desc, false);
  expectCounterClockwise(mesh, [&](glm::vec2 uv) { return evaluateSphere(desc, uv); });
  // Outward: the geometric normal also agrees with the direction from the centre.
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const glm::vec3 p0 = mesh.positions[mesh.indices[3 * t]];
    const glm::vec3 p1 = mesh.positions[mesh.indices[3 * t + 1]];
    const glm::vec3 p2 = mesh.positions[mesh.indices[3 * t + 2]];
    EXPECT_GT(glm::dot(glm::cross(p1 - p0, p2 - p0), p0 + p1 + p2), 0.0f) << "triangle " << t;
  }
}

TEST(SphereTest, PolesAreFiniteAndExact) {
  const SphereDesc desc{.radius = 2.0f, .segmentsU = 8, .segmentsV = 4};
  const MeshData mesh = makeSphere(desc, true);
  int north = 0, south = 0;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    EXPECT_TRUE(finite(mesh.positions[i]) && finite(mesh.normals[i]) &&
                finite(glm::vec3(mesh.tangents[i])) && std::isfinite(mesh.tangents[i].w))
        << "vertex " << i;
    const glm::vec2 uv = mesh.uvs[i];
    if (uv.y != 0.0f && uv.y != 1.0f) continue;
    (uv.y == 0.0f ? north : south)++;
    EXPECT_EQ(mesh.normals[i], glm::vec3(0.0f, uv.y == 0.0f ? 1.0f : -1.0f, 0.0f));
    EXPECT_EQ(mesh.positions[i], glm::vec3(0.0f, uv.y == 0.0f ? 2.0f : -2.0f, 0.0f));
    // One vertex per segment, at the segment centre.
    const float segment = uv.x * 8.0f - 0.5f;
    EXPECT_NEAR(segment, std::round(segment), 1e-5f) << "pole vertex " << i << " u " << uv.x;
    // The analytic +u direction at longitude 2 pi (u - 1/2) (0 on +Z at u = 1/2).
    const float longitude = 2 * kPi * (uv.x - 0.5f);
    expectNear(glm::vec3(mesh.tangents[i]), {std::cos(longitude), 0.0f, -std::sin(longitude)},
               1e-6f, "pole tangent", int(i));
  }
  EXPECT_EQ(north, 8);
  EXPECT_EQ(south, 8);
  for (float v : {0.0f, 1.0f}) {
    const SurfacePoint p = evaluateSphere(desc, {0.3f, v});
    EXPECT_EQ(p.dPdu, glm::vec3(0.0f));
    EXPECT_TRUE(finite(p.normal) && finite(glm::vec3(p.tangent)) && finite(p.dPdv));
  }
}

TEST(SphereTest, SeamVerticesCoincide) {
  const SphereDesc desc{.radius = 1.0f, .segmentsU = 12, .segmentsV = 6};
  const MeshData mesh = makeSphere(desc, true);
  int seams = 0;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    if (mesh.uvs[i].x != 0.0f) continue;
    for (std::size_t j = 0; j < mesh.vertexCount(); ++j) {
      if (mesh.uvs[j] != glm::vec2(1.0f, mesh.uvs[i].y)) continue;
      ++seams;
      expectNear(mesh.positions[i], mesh.positions[j], 1e-6f, "seam position", int(i));
      expectNear(mesh.normals[i], mesh.normals[j], 1e-6f, "seam normal", int(i));
      expectNear(glm::vec3(mesh.tangents[i]), glm::vec3(mesh.tangents[j]), 1e-6f, "seam tangent",
                 int(i));
    }
  }
  EXPECT_EQ(seams, 5);  // every interior ring
}

// The seam (u = 0 and u = 1), where a texture's left and right edges meet, is on the side the
// default camera does not see (issue 14: a brick pattern drew a hard line through the middle of
// the view), and the middle of the texture (u = 0.5) faces the camera.
TEST(SphereTest, SeamIsOnTheFarSideFromTheDefaultCamera) {
  const SphereDesc desc{};
  const glm::vec3 eye = glm::inverse(defaultCamera(ShapeKind::Sphere, 1.0f).view)[3];
  for (float v = 0.02f; v < 0.99f; v += 0.02f)
    for (float u : {0.0f, 1.0f}) {
      const SurfacePoint p = evaluateSphere(desc, {u, v});
      EXPECT_LT(glm::dot(p.normal, eye - p.position), 0.0f) << "seam point at v = " << v << " is seen";
    }
  const SurfacePoint centre = evaluateSphere(desc, {0.5f, 0.5f});
  EXPECT_GT(glm::dot(centre.normal, glm::normalize(eye - centre.position)), 0.98f);
}

TEST(SphereTest, FrameMatchesDerivativesAwayFromPoles) {
  const SphereDesc desc{.radius = 1.25f};
  // dP/du has magnitude 2 pi r sin(pi v): away from the poles the normal is its cross product.
  // Central differences with eps = 1e-3 err by eps^2/6 |P'''| ~ (2 pi)^3 r 1e-6 / 6 ~ 5e-5.
  expectFrameConsistent([&](glm::vec2 uv) { return evaluateSphere(desc, uv); }, 0.02f, 0.98f,
                        5e-4f);
}

TEST(SphereTest, BitangentIsImageUpAtPoles) {
  const SphereDesc desc{.radius = 1.0f};
  for (float v : {0.0f, 1.0f}) {
    for (float u : {0.0f, 0.1f, 0.37f, 0.5f, 0.9f}) {
      const SurfacePoint p = evaluateSphere(desc, {u, v});
      const glm::vec3 bitangent = p.tangent.w * glm::cross(p.normal, glm::vec3(p.tangent));
      EXPECT_GT(glm::dot(bitangent, -glm::normalize(p.dPdv)), 0.999f) << "u " << u << " v " << v;
      EXPECT_NEAR(glm::dot(p.normal, glm::vec3(p.tangent)), 0.0f, 1e-6f);
    }
  }
}

// dN/du, dN/dv are the derivatives of the unit normal: central differences of evaluate().normal.
// eps = 1e-3: truncation eps^2/6 |n'''| <= (2 pi)^3 1e-6 / 6 ~ 4e-5, float rounding of n
// ~6e-8 / 2e-3 = 3e-5.
void expectNormalDerivatives(const Evaluate& evaluate, float vMin, float vMax) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> uDist(0.0f, 1.0f), vDist(vMin, vMax);
  constexpr float kEps = 1e-3f;
  for (int i = 0; i < 500; ++i) {
    const glm::vec2 uv(uDist(rng), vDist(rng));
    const SurfacePoint p = evaluate(uv);
    const glm::vec2 du(kEps, 0.0f), dv(0.0f, kEps);
    const glm::vec3 fdU =
        (evaluate(uv + du).normal - evaluate(uv - du).normal) / ((uv + du).x - (uv - du).x);
    const glm::vec3 fdV =
        (evaluate(uv + dv).normal - evaluate(uv - dv).normal) / ((uv + dv).y - (uv - dv).y);
    expectNear(p.dNdu, fdU, 3e-4f, "dNdu", i);
    expectNear(p.dNdv, fdV, 3e-4f, "dNdv", i);
    // n stays unit, so its derivatives are tangent.
    EXPECT_NEAR(glm::dot(p.dNdu, p.normal), 0.0f, 1e-5f) << "sample " << i;
    EXPECT_NEAR(glm::dot(p.dNdv, p.normal), 0.0f, 1e-5f) << "sample " << i;
  }
}

// Gaussian curvature K = det(II) / det(I) = dot(n_u x n_v, n) / dot(f_u x f_v, n): the ratio of the
// areas the Gauss map and the surface sweep, independent of the orientation of (u, v).
float gaussianCurvature(const SurfacePoint& p) {
  return glm::dot(glm::cross(p.dNdu, p.dNdv), p.normal) /
         glm::dot(glm::cross(p.dPdu, p.dPdv), p.normal);
}

TEST(NormalDerivativeTest, PlaneIsZero) {
  const PlaneDesc desc{.width = 3.0f, .height = 1.5f};
  const SurfacePoint p = evaluatePlane(desc, {0.3f, 0.8f});
  EXPECT_EQ(p.dNdu, glm::vec3(0.0f));
  EXPECT_EQ(p.dNdv, glm::vec3(0.0f));
  expectNormalDerivatives([&](glm::vec2 uv) { return evaluatePlane(desc, uv); }, 0.0f, 1.0f);
}

TEST(NormalDerivativeTest, SphereMatchesFiniteDifferences) {
  const SphereDesc desc{.radius = 1.25f};
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluateSphere(desc, uv); };
  expectNormalDerivatives(evaluate, 0.02f, 0.98f);
  EXPECT_NEAR(gaussianCurvature(evaluate({0.2f, 0.3f})), 1.0f / (1.25f * 1.25f), 1e-5f);
}

TEST(NormalDerivativeTest, TorusMatchesFiniteDifferences) {
  const TorusDesc desc;
  expectNormalDerivatives([&](glm::vec2 uv) { return evaluateTorus(desc, uv); }, 0.0f, 1.0f);
}

TEST(TorusTest, MeshMatchesExactSurface) {
  const TorusDesc desc{.majorRadius = 1.5f, .minorRadius = 0.5f, .segmentsU = 24, .segmentsV = 12};
  const MeshData mesh = makeTorus(desc, true);
  EXPECT_EQ(mesh.vertexCount(), 25u * 13u);
  EXPECT_EQ(mesh.triangleCount(), 2u * 24u * 12u);
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluateTorus(desc, uv); };
  expectMeshMatches(mesh, evaluate);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    // Every vertex lies on the tube: distance r from the centre circle of radius R in y = 0.
    const glm::vec3 q = mesh.positions[i];
    const float ring = std::sqrt(q.x * q.x + q.z * q.z);
    EXPECT_NEAR(std::hypot(ring - 1.5f, q.y), 0.5f, 1e-6f) << "vertex " << i;
  }
  EXPECT_TRUE(makeTorus(desc, false).tangents.empty());
}

TEST(TorusTest, DefaultsAndLayout) {
  const TorusDesc desc;
  EXPECT_EQ(desc.majorRadius, 1.0f);
  EXPECT_EQ(desc.minorRadius, 0.35f);
  EXPECT_EQ(desc.segmentsU, 96);
  EXPECT_EQ(desc.segmentsV, 48);
  // u = 0, v = 0: the outer equator on +Z; v = 0.25 is the bottom of the tube (v goes down first).
  const SurfacePoint p = evaluateTorus(desc, {0.0f, 0.0f});
  expectNear(p.position, {0.0f, 0.0f, 1.35f}, 1e-6f, "outer equator", 0);
  expectNear(p.normal, {0.0f, 0.0f, 1.0f}, 1e-6f, "outer normal", 0);
  expectNear(evaluateTorus(desc, {0.0f, 0.25f}).normal, {0.0f, -1.0f, 0.0f}, 1e-6f, "bottom", 0);
  expectNear(evaluateTorus(desc, {0.25f, 0.5f}).position, {0.65f, 0.0f, 0.0f}, 1e-6f, "inner", 0);
  expectNear(evaluateTorus(desc, {0.25f, 0.5f}).normal, {-1.0f, 0.0f, 0.0f}, 1e-6f, "inner n", 0);
}

TEST(TorusTest, WindingIsCounterClockwiseFromOutside) {
  const TorusDesc desc{.segmentsU = 32, .segmentsV = 16};
  expectCounterClockwise(makeTorus(desc, false),
                         [&](glm::vec2 uv) { return evaluateTorus(desc, uv); });
}

TEST(TorusTest, FrameMatchesDerivatives) {
  // eps = 1e-3: truncation eps^2/6 |P'''| <= (2 pi)^3 (R + r) 1e-6 / 6 ~ 6e-5.
  expectFrameConsistent([](glm::vec2 uv) { return evaluateTorus({}, uv); }, 0.0f, 1.0f, 5e-4f);
}

TEST(TorusTest, SeamVerticesCoincide) {
  const TorusDesc desc{.segmentsU = 12, .segmentsV = 6};
  const MeshData mesh = makeTorus(desc, true);
  int seams = 0;
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    const glm::vec2 uv = mesh.uvs[i];
    if (uv.x != 0.0f && uv.y != 0.0f) continue;
    ++seams;
    const glm::vec2 other(uv.x == 0.0f ? 1.0f : uv.x, uv.y == 0.0f ? 1.0f : uv.y);
    const SurfacePoint q = evaluateTorus(desc, other);
    expectNear(mesh.positions[i], q.position, 1e-6f, "seam position", int(i));
    expectNear(mesh.normals[i], q.normal, 1e-6f, "seam normal", int(i));
  }
  EXPECT_EQ(seams, 13 + 7 - 1);
}

TEST(TorusTest, GaussianCurvatureHasBothSigns) {
  const TorusDesc desc;
  const float bigR = desc.majorRadius, r = desc.minorRadius;
  EXPECT_GT(gaussianCurvature(evaluateTorus(desc, {0.1f, 0.0f})), 0.0f);  // outer equator
  EXPECT_LT(gaussianCurvature(evaluateTorus(desc, {0.1f, 0.5f})), 0.0f);  // inner equator
  // K = cos(theta) / (r (R + r cos theta)), theta = 2 pi v; zero on the top and bottom circles.
  for (int i = 0; i <= 40; ++i) {
    const float v = i / 40.0f;
    const float c = std::cos(2.0f * kPi * v);
    const float expected = c / (r * (bigR + r * c));
    EXPECT_NEAR(gaussianCurvature(evaluateTorus(desc, {0.37f, v})), expected, 1e-4f) << "v " << v;
  }
  // The outer half bulges like a sphere (n_u along +f_u), the inner half saddles (against it).
  const SurfacePoint outer = evaluateTorus(desc, {0.3f, 0.1f});
  const SurfacePoint inner = evaluateTorus(desc, {0.3f, 0.6f});
  EXPECT_GT(glm::dot(outer.dNdu, outer.dPdu), 0.0f);
  EXPECT_LT(glm::dot(inner.dNdu, inner.dPdu), 0.0f);
}

// The cone: the mesh on the exact surface, counter-clockwise from outside with no degenerate
// triangle (the apex row has one vertex per segment), the frame and n_u from finite differences
// away from the apex, and at the apex finite values: f_u = 0 and the normal of each u's line.
TEST(ConeTest, MeshMatchesExactSurface) {
  const ConeDesc desc{.radius = 0.8f, .height = 1.6f, .segmentsU = 24, .segmentsV = 6};
  const MeshData mesh = makeCone(desc, true);
  EXPECT_EQ(mesh.vertexCount(), 24u + 6u * 25u);
  EXPECT_EQ(mesh.triangleCount(), 24u + 2u * 24u * 5u);
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluateCone(desc, uv); };
  expectMeshMatches(mesh, evaluate);
  expectCounterClockwise(mesh, evaluate);
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    // On the cone: distance from the axis (height/2 - y) radius / height.
    const glm::vec3 q = mesh.positions[i];
    EXPECT_NEAR(std::hypot(q.x, q.z), (0.8f - q.y) * 0.5f, 1e-6f) << "vertex " << i;
  }
}

TEST(ConeTest, FrameAndNormalDerivativesMatchFiniteDifferences) {
  const ConeDesc desc;
  const Evaluate evaluate = [&](glm::vec2 uv) { return evaluateCone(desc, uv); };
  expectFrameConsistent(evaluate, 0.05f, 1.0f, 2e-3f);
  expectNormalDerivatives(evaluate, 0.05f, 1.0f);
}

TEST(ConeTest, ApexIsFinite) {
  const ConeDesc desc;
  for (float u : {0.0f, 0.3f, 0.75f}) {
    const SurfacePoint p = evaluateCone(desc, {u, 0.0f});
    EXPECT_TRUE(finite(p.position) && finite(p.normal) && finite(glm::vec3(p.tangent)) &&
                finite(p.dNdu));
    expectNear(p.position, {0.0f, 0.8f, 0.0f}, 1e-7f, "apex", 0);
    EXPECT_EQ(p.dPdu, glm::vec3(0.0f));
    // The normal leans out along e(u) by the half-angle: (height e + radius Y) / slant.
    const float slant = std::hypot(0.8f, 1.6f);
    expectNear(
        p.normal,
        {1.6f / slant * std::sin(2 * kPi * u), 0.8f / slant, 1.6f / slant * std::cos(2 * kPi * u)},
        1e-6f, "apex normal", 0);
  }
}

}  // namespace
}  // namespace wrinkle
