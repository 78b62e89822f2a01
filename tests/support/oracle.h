// An independent CPU evaluation of what the forward pass should draw: rays through pixel centres,
// intersected with the same triangles, the same Phong formula (GLM, double where it helps), and the
// sRGB encoding. It shares no code with the shaders, only the formulas' sources.
#pragma once

#include <cmath>
#include <optional>

#include <glm/glm.hpp>

#include "image/image_data.h"
#include "scene/scene.h"

namespace wrinkle::test {

struct Hit {
  float t = 0;
  glm::vec3 positionView{0};
  glm::vec3 normalView{0};   // interpolated, not normalized
  glm::vec4 tangentView{0};  // interpolated, w interpolated too
  glm::vec2 uv{0};
  float minBarycentric = 0;  // distance to the nearest triangle edge, in barycentric units
};

/// The eye-space ray through the centre of pixel (x, y), row 0 at the top.
inline void pixelRay(const Camera& cam, int x, int y, int width, int height, glm::vec3& origin, glm::vec3& dir) {
  const float ndcX = (2.0f * (float(x) + 0.5f) / float(width)) - 1.0f;
  const float ndcY = 1.0f - (2.0f * (float(y) + 0.5f) / float(height));  // +Y up
  const glm::mat4 inv = glm::inverse(cam.projection);
  glm::vec4 nearP = inv * glm::vec4(ndcX, ndcY, 0.0f, 1.0f);
  glm::vec4 farP = inv * glm::vec4(ndcX, ndcY, 1.0f, 1.0f);
  origin = glm::vec3(nearP) / nearP.w;
  dir = glm::normalize(glm::vec3(farP) / farP.w - origin);
}

/// The nearest front-facing hit of the ray with `obj` (culling back faces as the pipeline does).
inline std::optional<Hit> intersect(const SceneObject& obj, const glm::mat4& view, glm::vec3 origin, glm::vec3 dir) {
  const glm::mat4 mv = view * obj.model;
  const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(mv)));
  const MeshData& m = obj.mesh;
  std::optional<Hit> best;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    const std::uint32_t id[3] = {m.indices[i], m.indices[i + 1], m.indices[i + 2]};
    glm::dvec3 p[3];
    for (int k = 0; k < 3; ++k) p[k] = glm::dvec3(glm::vec3(mv * glm::vec4(m.positions[id[k]], 1.0f)));
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec3 faceN = glm::cross(e1, e2);
    if (glm::dot(faceN, glm::dvec3(dir)) >= 0) continue;  // back face or edge-on: culled
    // Moller-Trumbore.
    const glm::dvec3 pv = glm::cross(glm::dvec3(dir), e2);
    const double det = glm::dot(e1, pv);
    const glm::dvec3 tv = glm::dvec3(origin) - p[0];
    const double b1 = glm::dot(tv, pv) / det;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double b2 = glm::dot(glm::dvec3(dir), qv) / det;
    const double t = glm::dot(e2, qv) / det;
    const double b0 = 1.0 - b1 - b2;
    if (b0 < 0 || b1 < 0 || b2 < 0 || t <= 0) continue;
    if (best && best->t <= t) continue;
    Hit h;
    h.t = float(t);
    h.positionView = glm::vec3(glm::dvec3(origin) + t * glm::dvec3(dir));
    const float w[3] = {float(b0), float(b1), float(b2)};
    for (int k = 0; k < 3; ++k) {
      h.normalView += w[k] * (nm * m.normals[id[k]]);
      if (!m.uvs.empty()) h.uv += w[k] * m.uvs[id[k]];
      if (!m.tangents.empty())
        h.tangentView += w[k] * glm::vec4(glm::mat3(mv) * glm::vec3(m.tangents[id[k]]), m.tangents[id[k]].w);
    }
    h.minBarycentric = float(std::min({b0, b1, b2}));
    best = h;
  }
  return best;
}

/// The lecture's Phong formula (see shaders/include/lighting.glsl for the one deviation: no
/// highlight where N.L <= 0), in linear colour.
inline glm::vec3 phong(glm::vec3 N, glm::vec3 V, glm::vec3 L, const Material& m, const Light& light) {
  const double ndotl = glm::dot(glm::dvec3(N), glm::dvec3(L));
  glm::dvec3 c = double(m.ka) * glm::dvec3(light.ambient) * glm::dvec3(m.baseColor) +
                 double(m.kd) * std::max(ndotl, 0.0) * glm::dvec3(light.color) * glm::dvec3(m.baseColor);
  if (ndotl > 0) {
    const glm::dvec3 R = 2.0 * ndotl * glm::dvec3(N) - glm::dvec3(L);
    const double rv = std::max(glm::dot(R, glm::dvec3(V)), 0.0);
    c += double(m.ks) * std::pow(rv, double(m.shininess)) * glm::dvec3(light.color);
  }
  return glm::vec3(c);
}

/// Eye-space direction towards the light from an eye-space point.
inline glm::vec3 lightDirection(const Light& light, const glm::mat4& view, glm::vec3 positionView) {
  if (light.directional) return glm::normalize(glm::mat3(view) * light.position);
  return glm::normalize(glm::vec3(view * glm::vec4(light.position, 1.0f)) - positionView);
}

/// IEC 61966-2-1 sRGB encoding of a linear value in [0, 1], as an 8-bit code (unrounded).
inline double srgbEncode(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  const double s = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
  return 255.0 * s;
}

inline double srgbDecode(double code) {
  const double s = code / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}

inline glm::vec3 pixelRgb(const ImageData& img, int x, int y) {
  const auto* p = img.data<std::uint8_t>() + (std::size_t(y) * img.width + x) * 4;
  return {float(p[0]), float(p[1]), float(p[2])};
}

inline glm::vec4 pixelNormal(const ImageData& img, int x, int y) {
  const float* p = img.data<float>() + (std::size_t(y) * img.width + x) * 4;
  return {p[0], p[1], p[2], p[3]};
}

inline double angleDegrees(glm::vec3 a, glm::vec3 b) {
  const double c = glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b)));
  return glm::degrees(std::acos(std::clamp(c, -1.0, 1.0)));
}

}  // namespace wrinkle::test
