// Procedural heights phi(u, v) with exact first derivatives: the GLSL twin of engine/scene/height.cpp
// (keep them in step; tests compare the two through the rendered normals).
// Returns vec3(phi, dphi/du, dphi/dv).
#ifndef WRINKLE_HEIGHTS_GLSL
#define WRINKLE_HEIGHTS_GLSL

#include "wrinkle_shared.h"  // WRINKLE_HEIGHT_*

#ifndef WRINKLE_TWO_PI
#define WRINKLE_TWO_PI 6.28318530718
#endif

// phi = a/3 (sin 2 pi f u + sin 2 pi f v + sin 2 pi f (u + v)); arguments reduced to one turn first
// so large u keeps float precision and the pattern tiles exactly.
vec3 heightSines(vec2 uv, float a, float f) {
  float k = a / 3.0, w = WRINKLE_TWO_PI * f;
  vec3 t = fract(vec3(f * uv.x, f * uv.y, f * (uv.x + uv.y))) * WRINKLE_TWO_PI;
  vec3 s = sin(t), c = cos(t);
  return vec3(k * (s.x + s.y + s.z), k * w * (c.x + c.z), k * w * (c.y + c.z));
}

// A Gaussian bump (sigma = 0.1 cell) centred in each cell of size 1/f.
vec3 heightBumps(vec2 uv, float a, float f) {
  const float s2 = 0.1 * 0.1;
  vec2 p = fract(f * uv) - 0.5;
  float h = a * exp(-dot(p, p) / (2.0 * s2));
  return vec3(h, -h * p.x / s2 * f, -h * p.y / s2 * f);
}

// Running-bond bricks with rounded (quintic smootherstep) mortar edges; see height.cpp.
vec2 jointProfile(float d) {
  const float mortarHalf = 0.05, bevel = 0.1;
  float t = (d - mortarHalf) / bevel;
  if (t <= 0.0) return vec2(0.0);
  if (t >= 1.0) return vec2(1.0, 0.0);
  return vec2(t * t * t * (t * (6.0 * t - 15.0) + 10.0), 30.0 * t * t * (t - 1.0) * (t - 1.0) / bevel);
}

vec3 heightBricks(vec2 uv, float a, float f) {
  float rowCoord = 2.0 * f * uv.y;
  float row = floor(rowCoord);
  float odd = row - 2.0 * floor(0.5 * row);
  float x = 2.0 * fract(f * uv.x + 0.5 * odd);
  float y = rowCoord - row;
  float dx = min(x, 2.0 - x), dy = min(y, 1.0 - y);
  float sx = x < 1.0 ? 1.0 : -1.0, sy = y < 0.5 ? 1.0 : -1.0;
  vec2 px = jointProfile(dx), py = jointProfile(dy);
  return vec3(a * px.x * py.x, a * px.y * sx * 2.0 * f * py.x, a * px.x * py.y * sy * 2.0 * f);
}

#ifdef WRINKLE_USER_HEIGHT
// The user's height(), with its reference derivatives; after the built-in heights, which the
// user's file may call (its #include of this file then finds them defined).
#include "height_shader.glsl"
#endif

// A WRINKLE_USER_HEIGHT variant evaluates the user's function, whatever `function` says, with
// the reference derivatives of step f (FrameUniforms.height.z).
vec3 evaluateHeight(int function, vec2 uv, float a, float f) {
#ifdef WRINKLE_USER_HEIGHT
  return heightShaderReference(uv, f);
#endif
  if (function == WRINKLE_HEIGHT_BUMPS) return heightBumps(uv, a, f);
  if (function == WRINKLE_HEIGHT_BRICKS) return heightBricks(uv, a, f);
  return heightSines(uv, a, f);
}

#endif
