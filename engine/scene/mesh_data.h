// CPU-side triangle meshes: separate attribute streams, so a draw uploads only the streams its
// material needs (no tangent stream without a normal map).
//
// Conventions (the glTF ones, used throughout wrinkle):
// - UV origin at the top-left of the image: v grows downward in the texture.
// - Tangent-space normal maps are "OpenGL" (+Y = up in the image, i.e. towards -v).
// - tangent.xyz points along +u; tangent.w = +1 or -1 is the handedness, and the bitangent is
//   B = tangent.w * cross(N, T), pointing along -v (up in the image). An unmirrored layout
//   (u right, v down, seen from the front) has w = +1.
// - Front faces are counter-clockwise seen from the side the normal points to.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace wrinkle {

struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;   // unit
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec4> tangents;  // empty when no tangent frame is needed
  std::vector<std::uint32_t> indices;  // triangle list

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
};

}  // namespace wrinkle
