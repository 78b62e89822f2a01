// generateTangents (tangents.h) without building the output MeshData: the re-indexing as arrays
// on huge pages, for `wrinkle tangents` (gltf/export.cpp), which writes them to the file as they
// are. Internal: not part of the engine's API.
#pragma once

#include <cstdint>

#include "core/huge_pages.h"
#include "geometry/tangents.h"

namespace wrinkle {

struct TangentFrames {
  HugeVector<std::uint32_t> indices;  // per corner: output vertex
  HugeVector<std::uint32_t> source;   // per output vertex: the input vertex it copies
  HugeVector<glm::vec4> tangents;     // per output vertex
};

/// What generateTangents computes: its MeshData has positions[o] = mesh.positions[source[o]]
/// (likewise normals and uvs), tangents and indices as here.
TangentFrames generateTangentFrames(const MeshData& mesh, TangentStats* stats = nullptr);

}  // namespace wrinkle
