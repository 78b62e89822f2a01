// Procedural shapes with analytic positions, normals, UVs and tangent frames.
// Each shape is a parametric surface f(u, v), (u, v) in [0,1]^2, with the conventions of
// mesh_data.h. evaluate*() gives the exact surface point (used as ground truth by tests and by
// the bump-method study); make*() tessellates it.
#pragma once

#include <glm/glm.hpp>

#include "mesh_data.h"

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

SurfacePoint evaluatePlane(const PlaneDesc& desc, glm::vec2 uv);
SurfacePoint evaluateSphere(const SphereDesc& desc, glm::vec2 uv);

/// withTangents = false leaves MeshData::tangents empty.
MeshData makePlane(const PlaneDesc& desc, bool withTangents);
MeshData makeSphere(const SphereDesc& desc, bool withTangents);

}  // namespace wrinkle
