// Tangent frames compatible with MikkTSpace (Mikkelsen 2008), the algorithm the glTF 2.0
// specification recommends when a mesh has a normal map but no TANGENT, and what bakers use.
//
// Output convention is glTF's (scene/mesh_data.h): tangent.xyz along +u, w = +-1 with the bitangent
// B = w * cross(N, T) pointing along -v (image-up, since glTF's v grows downward). MikkTSpace
// itself works with v up; the conversion is the sign of w (see geometry/tangents.cpp).
#pragma once

#include <cstddef>

#include "scene/mesh_data.h"

namespace wrinkle {

struct TangentStats {
  std::size_t triangles = 0;
  std::size_t degenerateTriangles = 0;  // zero area in position or in UV
  std::size_t verticesIn = 0;
  std::size_t verticesOut = 0;  // after re-indexing: vertices split where frames differ
};

/// Generates tangents for every vertex of a triangle mesh with positions, normals and UVs.
/// Works on unwelded triangles (one corner per index), as MikkTSpace does, then re-indexes: corners
/// with identical position, normal, uv and tangent share a vertex. The returned mesh may have more
/// vertices than the input (a vertex shared across a mirror seam is split) and has the same
/// triangles in the same order. Degenerate triangles and zero-area UVs get a finite frame
/// (a tangent perpendicular to N, w = +1), never NaN.
MeshData generateTangents(const MeshData& mesh, TangentStats* stats = nullptr);

}  // namespace wrinkle
