// A texture's placement on its UV set (glTF KHR_texture_transform): uv' = offset + R * (scale *
// uv), and the turn and mirror of the normal map's tangent frame that goes with it.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace wrinkle {

struct UvTransform {
  glm::vec2 offset{0.0f};
  float rotation = 0.0f;  // radians: the UVs turn counter-clockwise, the image clockwise
  glm::vec2 scale{1.0f};

  bool isIdentity() const {
    return offset == glm::vec2(0.0f) && rotation == 0.0f && scale == glm::vec2(1.0f);
  }

  /// The affine map as rows: u' = dot(rows[0], (u, v, 1)), v' = dot(rows[1], (u, v, 1)).
  /// R is [[cos, sin], [-sin, cos]] (rows): the matrix of the extension's example ("rotation
  /// 1.5708, offset (0, 1), scale 0.5 uses the lower left quadrant rotated clockwise") and of
  /// Khronos' sample viewer and three.js. The GLSL snippet of the extension's README writes its
  /// transpose, which contradicts that example.
  void rows(glm::vec3& row0, glm::vec3& row1) const {
    const float c = std::cos(rotation), s = std::sin(rotation);
    row0 = {c * scale.x, s * scale.y, offset.x};
    row1 = {-s * scale.x, c * scale.y, offset.y};
  }

  /// The 2x2 map of a normal-map texel's tangent-plane components (x along +u', y along -v', the
  /// image's right and up) to the mesh's tangent frame (x along +u, y along -v, the frame the
  /// vertex tangents carry): n.xy(mesh) = M * n.xy(texel), n.z unchanged.
  ///
  /// Derivation. In the frame coordinates x = u, y = -v (flip F = diag(1, -1)) the texture's
  /// linear part is A = F R S F. The texel holds the normal of a relief h' over the image; placed
  /// by A, the surface carries h(x) = h'(A x), whose gradient is A^T grad h'. Only A's rotation and
  /// the signs of its scale are kept: A_frame = F R F * sign(S), an orthogonal matrix (a turn, or a
  /// mirror when exactly one scale is negative), so M = A_frame^T = sign(S) * F R^T F turns and
  /// mirrors the texel's direction and keeps its tilt: a quarter turn of the UVs turns the relief
  /// a quarter turn, a mirroring scale mirrors it, and bumps stay bumps.
  ///
  /// The scale's magnitudes are dropped on purpose, also when they differ between u and v. A
  /// glTF normal map stores unit directions whose strength is normalTexture.scale, not gradients in
  /// units of the texture: tiling a map (scale 4) must not make its relief four times steeper, and
  /// gltfpack's UV dequantization (scales of about 15 and 16, different on u and v, on
  /// NormalTangentTest) must light exactly like the unquantized file. Honouring a non-uniform
  /// magnitude (diag(|sx|, |sy|) in A^T) would tilt every texel towards the compressed axis and
  /// change the lighting of files that only re-encode their UVs. A scale of 0 counts as positive.
  glm::mat2 normalFrame() const {
    const float c = std::cos(rotation), s = std::sin(rotation);
    const float sx = scale.x < 0.0f ? -1.0f : 1.0f, sy = scale.y < 0.0f ? -1.0f : 1.0f;
    // F R^T F with R^T = [[c, -s], [s, c]] (rows) is [[c, s], [-s, c]] (rows); then rows times
    // sign(S). glm is column-major: mat2(column0, column1).
    return glm::mat2(glm::vec2(sx * c, -sy * s), glm::vec2(sx * s, sy * c));
  }
};

}  // namespace wrinkle
