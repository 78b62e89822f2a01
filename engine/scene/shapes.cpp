// Exact evaluation and tessellation of the procedural shapes (conventions: mesh_data.h, glTF).
//
// Orientation: v grows downward in the image, so seen from the front f_u points right and f_v
// points down; f_u x f_v then points into the surface, and the outward normal is
// normalize(f_v x f_u). The bitangent cross(N, T) (w = +1) is image-up, i.e. along -f_v.
#include "scene/shapes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace wrinkle {
namespace {

constexpr double kPi = std::numbers::pi;

glm::vec3 toVec3(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

void appendVertex(MeshData& mesh, const SurfacePoint& p, glm::vec2 uv, bool withTangents) {
  mesh.positions.push_back(p.position);
  mesh.normals.push_back(p.normal);
  mesh.uvs.push_back(uv);
  if (withTangents) mesh.tangents.push_back(p.tangent);
}

void appendTriangle(MeshData& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// One grid cell with corners top-left (a), top-right (b), bottom-left (c), bottom-right (d), in
// image terms. Seen from the front u goes right and v down, so a -> c -> d is counter-clockwise.
void appendQuad(MeshData& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c,
                std::uint32_t d) {
  appendTriangle(mesh, a, c, d);
  appendTriangle(mesh, a, d, b);
}

float toFloat(int i, int n) { return static_cast<float>(static_cast<double>(i) / n); }

}  // namespace

SurfacePoint evaluatePlane(const PlaneDesc& desc, glm::vec2 uv) {
  SurfacePoint p;
  p.position = {(uv.x - 0.5f) * desc.width, (0.5f - uv.y) * desc.height, 0.0f};
  p.dPdu = {desc.width, 0.0f, 0.0f};
  p.dPdv = {0.0f, -desc.height, 0.0f};
  p.normal = {0.0f, 0.0f, 1.0f};  // normalize(f_v x f_u) = +Z for positive width and height
  p.tangent = {1.0f, 0.0f, 0.0f, 1.0f};
  // dNdu = dNdv = 0 (the default): a plane does not bend, so Blinn's approximation is exact here.
  return p;
}

namespace {

// Longitude, 0 on +Z (towards the default camera) at u = 0.5, growing towards +X: the seam (u = 0
// and 1) is on -Z, out of the default view.
double sphereLongitude(float u) { return 2.0 * kPi * (double(u) - 0.5); }

struct SinCos {
  double sin, cos;
};

// The sine and cosine of the polar angle pi v from +Y.
SinCos sphereLatitude(float v) {
  // sin(pi) in floating point is 1.2e-16, not 0: pin the poles so that their normals are exactly
  // +-Y and f_u is exactly zero there.
  if (v == 0.0f) return {0.0, 1.0};
  if (v == 1.0f) return {0.0, -1.0};
  const double theta = kPi * v;
  return {std::sin(theta), std::cos(theta)};
}

// The point at a latitude and a longitude, from their sines and cosines.
SurfacePoint spherePoint(const SphereDesc& desc, SinCos latitude, double sinPhi, double cosPhi) {
  const double r = desc.radius;
  const double sinTheta = latitude.sin, cosTheta = latitude.cos;
  SurfacePoint p;
  p.normal = toVec3(sinTheta * sinPhi, cosTheta, sinTheta * cosPhi);
  p.position = toVec3(r * sinTheta * sinPhi, r * cosTheta, r * sinTheta * cosPhi);
  p.dPdu = toVec3(2.0 * kPi * r * sinTheta * cosPhi, 0.0, -2.0 * kPi * r * sinTheta * sinPhi);
  p.dPdv = toVec3(kPi * r * cosTheta * sinPhi, -kPi * r * sinTheta, kPi * r * cosTheta * cosPhi);
  // f_u / |f_u| does not depend on theta, so its limit at the poles is the same finite direction:
  // the frame stays defined where N = f_u x f_v vanishes (docs/methods.md, "The surface and its
  // bump").
  p.tangent = glm::vec4(toVec3(cosPhi, 0.0, -sinPhi), 1.0f);
  // n = P / r, so n_u = f_u / r and n_v = f_v / r (both principal curvatures 1/r).
  p.dNdu = p.dPdu / desc.radius;
  p.dNdv = p.dPdv / desc.radius;
  return p;
}

}  // namespace

SurfacePoint evaluateSphere(const SphereDesc& desc, glm::vec2 uv) {
  const double phi = sphereLongitude(uv.x);
  return spherePoint(desc, sphereLatitude(uv.y), std::sin(phi), std::cos(phi));
}

SphereRows::SphereRows(const SphereDesc& desc, std::vector<float> us)
    : desc_(desc), us_(std::move(us)) {
  sinPhi_.reserve(us_.size());
  cosPhi_.reserve(us_.size());
  for (float u : us_) {
    const double phi = sphereLongitude(u);
    sinPhi_.push_back(std::sin(phi));
    cosPhi_.push_back(std::cos(phi));
  }
}

void SphereRows::row(float v, SurfacePoint* out) const {
  const SinCos latitude = sphereLatitude(v);
  for (std::size_t i = 0; i < us_.size(); ++i)
    out[i] = spherePoint(desc_, latitude, sinPhi_[i], cosPhi_[i]);
}

SurfacePoint evaluateTorus(const TorusDesc& desc, glm::vec2 uv) {
  const double bigR = desc.majorRadius;
  const double r = desc.minorRadius;
  const double phi = 2.0 * kPi * uv.x;    // around the axis, 0 on +Z, growing towards +X
  const double theta = 2.0 * kPi * uv.y;  // around the tube, 0 on the outer equator
  const double sinPhi = std::sin(phi), cosPhi = std::cos(phi);
  const double sinTheta = std::sin(theta), cosTheta = std::cos(theta);
  // e = outward direction from the axis, e' = de/dphi (the +u direction), Y the axis. The tube
  // turns with -sin(theta) Y so that f_v points down on the outside (v down, as on the sphere):
  // then e x e' = Y and Y x e' = -e give f_v x f_u along +n (outward), and cross(n, e') =
  // -f_v/|f_v|.
  const glm::dvec3 e(sinPhi, 0.0, cosPhi);
  const glm::dvec3 ePrime(cosPhi, 0.0, -sinPhi);
  const glm::dvec3 y(0.0, 1.0, 0.0);
  const double ring = bigR + r * cosTheta;  // distance from the axis
  const glm::dvec3 n = cosTheta * e - sinTheta * y;
  const glm::dvec3 dndv = 2.0 * kPi * (-sinTheta * e - cosTheta * y);

  SurfacePoint p;
  p.position = glm::vec3(ring * e - r * sinTheta * y);
  p.normal = glm::vec3(n);
  p.dPdu = glm::vec3(2.0 * kPi * ring * ePrime);
  p.dPdv = glm::vec3(r * dndv);  // the tube's circle: f_v = r n_v
  p.tangent = glm::vec4(glm::vec3(ePrime), 1.0f);
  // n_u = 2 pi cos(theta) e': the curvature along u is cos(theta) / ring, positive outside and
  // negative inside (where n turns against f_u), so K = cos(theta) / (r ring) changes sign.
  p.dNdu = glm::vec3(2.0 * kPi * cosTheta * ePrime);
  p.dNdv = glm::vec3(dndv);
  return p;
}

SurfacePoint evaluateCone(const ConeDesc& desc, glm::vec2 uv) {
  const double radius = desc.radius, height = desc.height, v = uv.y;
  const double phi = 2.0 * kPi * uv.x;
  const double slant = std::sqrt(radius * radius + height * height);
  // e outward from the axis, e' = de/dphi (the +u direction): e x e' = Y and Y x e' = -e, so
  // f_v x f_u = 2 pi v radius (radius Y + height e), outward and up.
  const glm::dvec3 e(std::sin(phi), 0.0, std::cos(phi));
  const glm::dvec3 ePrime(std::cos(phi), 0.0, -std::sin(phi));
  const glm::dvec3 y(0.0, 1.0, 0.0);
  SurfacePoint p;
  p.position = glm::vec3(v * radius * e + (0.5 - v) * height * y);
  p.dPdu = glm::vec3(2.0 * kPi * v * radius * ePrime);
  p.dPdv = glm::vec3(radius * e - height * y);
  p.normal = glm::vec3((height * e + radius * y) / slant);
  p.tangent = glm::vec4(glm::vec3(ePrime), 1.0f);
  // The cone bends around u only (a ruled surface, straight along v): n_u = 2 pi height e' / slant.
  p.dNdu = glm::vec3(2.0 * kPi * height * ePrime / slant);
  return p;
}

// A (nu + 1) x (nv + 1) vertex grid over the parameter square, both seams doubled so uv never wraps
// inside a triangle; texture coordinates are the parameter times uvScale. With u right and v down
// seen from the front, the quad order of appendQuad is counter-clockwise.
template <class Evaluate>
MeshData makeGrid(int nu, int nv, float uvScale, bool withTangents, Evaluate&& evaluate) {
  MeshData mesh;
  const std::size_t vertexCount = std::size_t(nu + 1) * std::size_t(nv + 1);
  mesh.positions.reserve(vertexCount);
  mesh.normals.reserve(vertexCount);
  mesh.uvs.reserve(vertexCount);
  if (withTangents) mesh.tangents.reserve(vertexCount);
  mesh.indices.reserve(std::size_t(nu) * std::size_t(nv) * 6);
  for (int j = 0; j <= nv; ++j) {
    for (int i = 0; i <= nu; ++i) {
      const glm::vec2 param(toFloat(i, nu), toFloat(j, nv));
      appendVertex(mesh, evaluate(param), param * uvScale, withTangents);
    }
  }
  const auto index = [nu](int i, int j) { return static_cast<std::uint32_t>(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      appendQuad(mesh, index(i, j), index(i + 1, j), index(i, j + 1), index(i + 1, j + 1));
    }
  }
  return mesh;
}

MeshData makePlane(const PlaneDesc& desc, bool withTangents) {
  // Positions come from the surface parameter in [0,1]^2; only the texture coordinates repeat.
  return makeGrid(std::max(desc.segmentsU, 1), std::max(desc.segmentsV, 1), desc.uvScale, withTangents,
                  [&](glm::vec2 param) { return evaluatePlane(desc, param); });
}

MeshData makeSphere(const SphereDesc& desc, bool withTangents) {
  // Fewer segments would flatten the sphere into a polygon or leave no ring between the poles.
  const int nu = std::max(desc.segmentsU, 3);
  const int nv = std::max(desc.segmentsV, 2);
  MeshData mesh;
  const std::size_t vertexCount = 2 * std::size_t(nu) + std::size_t(nv - 1) * std::size_t(nu + 1);
  mesh.positions.reserve(vertexCount);
  mesh.normals.reserve(vertexCount);
  mesh.uvs.reserve(vertexCount);
  if (withTangents) mesh.tangents.reserve(vertexCount);
  mesh.indices.reserve(std::size_t(nu) * std::size_t(nv - 1) * 6);

  std::vector<SurfacePoint> points(std::size_t(nu) + 1);
  const auto addRow = [&](const SphereRows& rows, float v) {
    rows.row(v, points.data());
    for (std::size_t i = 0; i < rows.us().size(); ++i)
      appendVertex(mesh, points[i], {rows.us()[i], v}, withTangents);
  };
  // A pole row has one vertex per segment, at the segment's centre u: the cap triangles then have
  // distinct uvs (no zero-area triangle in texture space, so tangent generation stays defined), and
  // each pole vertex carries the tangent of its own segment.
  std::vector<float> centres, us;
  for (int i = 0; i < nu; ++i) centres.push_back(static_cast<float>((i + 0.5) / nu));
  // Interior rings duplicate the seam vertex (u = 0 and u = 1) so that u does not wrap back to 0
  // inside a triangle.
  for (int i = 0; i <= nu; ++i) us.push_back(toFloat(i, nu));
  const SphereRows poleRows(desc, std::move(centres)), rings(desc, std::move(us));
  addRow(poleRows, 0.0f);
  for (int j = 1; j < nv; ++j) addRow(rings, toFloat(j, nv));
  addRow(poleRows, 1.0f);

  const auto ring = [nu](int i, int j) {
    return static_cast<std::uint32_t>(nu + (j - 1) * (nu + 1) + i);
  };
  const auto southPole = [nu, nv](int i) {
    return static_cast<std::uint32_t>(nu + (nv - 1) * (nu + 1) + i);
  };
  for (int i = 0; i < nu; ++i) {
    // The pole is above its two ring vertices in the image: pole -> bottom-left -> bottom-right.
    appendTriangle(mesh, static_cast<std::uint32_t>(i), ring(i, 1), ring(i + 1, 1));
  }
  for (int j = 1; j + 1 < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      appendQuad(mesh, ring(i, j), ring(i + 1, j), ring(i, j + 1), ring(i + 1, j + 1));
    }
  }
  for (int i = 0; i < nu; ++i) {
    // The pole is below: top-left -> pole -> top-right.
    appendTriangle(mesh, ring(i, nv - 1), southPole(i), ring(i + 1, nv - 1));
  }
  return mesh;
}

MeshData makeTorus(const TorusDesc& desc, bool withTangents) {
  // u right and v down seen from outside, as on the plane.
  return makeGrid(std::max(desc.segmentsU, 3), std::max(desc.segmentsV, 3), 1.0f, withTangents,
                  [&](glm::vec2 uv) { return evaluateTorus(desc, uv); });
}

MeshData makeCone(const ConeDesc& desc, bool withTangents) {
  const int nu = std::max(desc.segmentsU, 3);
  const int nv = std::max(desc.segmentsV, 1);
  MeshData mesh;
  const auto add = [&](glm::vec2 uv) {
    appendVertex(mesh, evaluateCone(desc, uv), uv, withTangents);
  };
  // The apex row as the sphere's poles: one vertex per segment at its centre u, with that u's
  // normal and tangent, so no triangle is degenerate in position or uv.
  for (int i = 0; i < nu; ++i) add({static_cast<float>((i + 0.5) / nu), 0.0f});
  for (int j = 1; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) add({toFloat(i, nu), toFloat(j, nv)});
  const auto ring = [nu](int i, int j) {
    return static_cast<std::uint32_t>(nu + (j - 1) * (nu + 1) + i);
  };
  for (int i = 0; i < nu; ++i)
    appendTriangle(mesh, static_cast<std::uint32_t>(i), ring(i, 1), ring(i + 1, 1));
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      appendQuad(mesh, ring(i, j), ring(i + 1, j), ring(i, j + 1), ring(i + 1, j + 1));
  return mesh;
}

}  // namespace wrinkle
