// A height written as a GLSL function, `float height(vec2 uv)` in surface units, in a file of the
// user's (HeightFunction::Shader, the playground): the engine maps the include name
// "wrinkle_height_shader.glsl" to that file (gpu/shader_compiler.h, IncludeMap), so glslang
// reports errors in it with its own name and lines. Included by every variant that defines
// WRINKLE_USER_HEIGHT. The file may also `#define PLAYGROUND_BASE_COLOR` and define
// `vec3 baseColor(vec2 uv)` (linear rgb).
//
// Its derivatives are finite differences in uv, with power-of-two steps so that uv +- k t is
// exact in fp32 (uv in [0, 1] has an ulp of at most 2^-23; only a step across a power of two
// upwards can round). For a feature of length L (phi ~ A sin(u / L)) and fp32's unit roundoff
// eps = 2^-24 on phi, the relative error of a slope is
//   central, 2nd order, step t (4 taps, blinn-height): t^2 / (6 L^2) + eps L / t, least at
//     t ~ cbrt(eps) L; the default t = 2^-12 = cbrt(2^-24) * 2^-4 is tuned for L = 1/16 uv
//     (2e-5 there; 5e-5 at L = 1/64, where the truncation takes over);
//   central, 6th order, step t (12 taps, heightShaderReference: the reference):
//     t^6 / (140 L^6) + 1.83 eps L / t, least at t ~ 0.16 L; the default t = 2^-9 is tuned for
//     L = 1/80 uv and stays under 4e-6 for L from 1/16 to 1/64 (1e-4 at L = 1/256).
// A slope error e moves the normal by at most e / 2 radians. The user's function rounds more than
// eps when it takes sin() of large arguments: its own fp32 error then sets the floor.
#ifndef WRINKLE_HEIGHT_SHADER_GLSL
#define WRINKLE_HEIGHT_SHADER_GLSL

// What the user's file must define, declared first: a file without it then fails at the link
// with "No function definition (body) found: height(vf2;", which the playground turns into a
// message about the user's file.
float height(vec2 uv);
// Declared before the user's file too, which may include heights.glsl (whose evaluateHeight()
// calls it in these variants).
vec3 heightShaderReference(vec2 uv, float t);

#include "wrinkle_height_shader.glsl"

#ifdef PLAYGROUND_BASE_COLOR
vec3 baseColor(vec2 uv);
#endif

// The 6th-order central difference of height() along `d` (a step in uv): the derivative in uv
// units. Coefficients (-1, 9, -45, 0, 45, -9, 1) / 60; truncation error t^6 phi^(7) / 140.
float heightDerivative6(vec2 uv, vec2 d, float t) {
  float d1 = height(uv + d) - height(uv - d);
  float d2 = height(uv + 2.0 * d) - height(uv - 2.0 * d);
  float d3 = height(uv + 3.0 * d) - height(uv - 3.0 * d);
  return (45.0 * d1 - 9.0 * d2 + d3) / (60.0 * t);
}

// (phi, phi_u, phi_v) with the 6th-order differences of step t: the reference of the exact
// method, and what blinn-analytic, the normal-map bake and the displaced vertices read.
vec3 heightShaderReference(vec2 uv, float t) {
  return vec3(height(uv), heightDerivative6(uv, vec2(t, 0.0), t), heightDerivative6(uv, vec2(0.0, t), t));
}

#endif
