// Procedural shapes with analytic positions, normals, UVs and tangent frames.
// Each shape is a parametric surface f(u, v), (u, v) in [0,1]^2, with the conventions of
// mesh_data.h. evaluate*() gives the exact surface point (used as ground truth by tests and by
// the bump-method study); make*() tessellates it.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh_data.h"

namespace wrinkle {

/// The exact surface at (u, v): f, f_u, f_v and the unit normal n (f_u x f_v points to -n with
/// glTF's downward v, so n = normalize(f_v x f_u); see shapes.cpp). At a pole, where f_u = 0,
/// tangent is still the finite limit of the +u direction.
struct SurfacePoint {
  glm::vec3 position;
  glm::vec3 dPdu;
  glm::vec3 dPdv;
  glm::vec3 normal;   // unit, outward / towards the front
  glm::vec4 tangent;  // unit xyz along +u, w handedness (+1 for these shapes)
  // Derivatives of the unit normal n (not of f_v x f_u): the exact normal of the displaced surface
  // f + phi n needs n_u and n_v (f~_u = f_u + phi_u n + phi n_u), the terms Blinn (1978) drops.
  glm::vec3 dNdu{0.0f};
  glm::vec3 dNdv{0.0f};
};

/// Plane in z = 0 facing +Z, centred at the origin: x = (u - 0.5) * width, y = (0.5 - v) * height.
struct PlaneDesc {
  float width = 2.0f;
  float height = 2.0f;
  int segmentsU = 1;
  int segmentsV = 1;
  float uvScale = 1.0f;  // texture repeats: uv in [0, uvScale]
};

/// UV sphere centred at the origin, north pole +Y at v = 0; u = 0 (and 1) on +Z, u grows towards +X
/// seen from +Z: P = r (sin(pi v) sin(2 pi u), cos(pi v), sin(pi v) cos(2 pi u)).
/// Pole rows have one vertex per segment (distinct u), with the analytic tangent there.
struct SphereDesc {
  float radius = 1.0f;
  int segmentsU = 64;  // around (longitude)
  int segmentsV = 32;  // pole to pole (latitude)
};

/// Torus around +Y, centred at the origin. u goes around the main ring like the sphere's longitude
/// (u = 0 on +Z, growing towards +X seen from above), v around the tube, starting on the outer
/// equator and going down the outside first, so that seen from outside u is right and v is down:
/// P = (R + r cos 2 pi v) e(u) - r sin(2 pi v) Y with e(u) = (sin 2 pi u, 0, cos 2 pi u).
/// The outer half (cos 2 pi v > 0) has positive Gaussian curvature, the inner half negative.
struct TorusDesc {
  float majorRadius = 1.0f;   // R, centre of the tube to the axis
  float minorRadius = 0.35f;  // r, radius of the tube (r < R: no self-intersection)
  int segmentsU = 96;         // around the main ring
  int segmentsV = 48;         // around the tube
};

/// Open cone around +Y, apex (0, height/2, 0) at v = 0, base rim at y = -height/2 at v = 1; u goes
/// around like the sphere's longitude (0 on +Z, towards +X seen from +Z):
/// P = v radius e(u) + (1/2 - v) height Y, e(u) = (sin 2 pi u, 0, cos 2 pi u). Seen from outside u
/// is right and v down. The normal (height e + radius Y) / slant does not depend on v, so at the
/// apex, where f_u = 0, it is the limit along each u: the apex row has one vertex per u.
struct ConeDesc {
  float radius = 0.8f;
  float height = 1.6f;
  int segmentsU = 64;
  int segmentsV = 16;
};

SurfacePoint evaluatePlane(const PlaneDesc& desc, glm::vec2 uv);
SurfacePoint evaluateSphere(const SphereDesc& desc, glm::vec2 uv);

/// evaluateSphere along rows of one v at a fixed list of us, bit for bit: the sine and cosine of
/// each u's longitude are taken once, and those of a row's latitude once a row (a mesh's vertices
/// lie in such rows: two of the four sines and cosines of every vertex were the same as the last
/// row's).
class SphereRows {
 public:
  SphereRows(const SphereDesc& desc, std::vector<float> us);
  const std::vector<float>& us() const { return us_; }
  /// out[i] = evaluateSphere(desc, {us()[i], v}); `out` holds us().size() points.
  void row(float v, SurfacePoint* out) const;

 private:
  SphereDesc desc_;
  std::vector<float> us_;
  std::vector<double> sinPhi_, cosPhi_;
};
SurfacePoint evaluateTorus(const TorusDesc& desc, glm::vec2 uv);
SurfacePoint evaluateCone(const ConeDesc& desc, glm::vec2 uv);

/// withTangents = false leaves MeshData::tangents empty.
MeshData makePlane(const PlaneDesc& desc, bool withTangents);
MeshData makeSphere(const SphereDesc& desc, bool withTangents);
/// A (segmentsU + 1) x (segmentsV + 1) grid: both seams are doubled so uv never wraps in a
/// triangle.
MeshData makeTorus(const TorusDesc& desc, bool withTangents);
/// The apex row has one vertex per segment (its centre u, with that u's normal and tangent), as the
/// sphere's poles; the rings below double the seam.
MeshData makeCone(const ConeDesc& desc, bool withTangents);

}  // namespace wrinkle
