// Screen-space derivatives with eye space's orientation. Vulkan's framebuffer y grows downward
// (row 0 at the top, even with wrinkle's negative viewport height), while eye space and the
// formulas below (written for OpenGL) have +y up: the y derivative must be negated. The debug
// define keeps Vulkan's sign, which a test shows to be wrong.
#ifndef WRINKLE_SCREEN_DERIVATIVES_GLSL
#define WRINKLE_SCREEN_DERIVATIVES_GLSL

#ifdef WRINKLE_DEBUG_FLIP_SCREEN_Y
#define screenDy(x) dFdy(x)
#else
#define screenDy(x) (-dFdy(x))
#endif

// Schueler 2006 ("Normal Mapping without Precomputed Tangents"): the frame whose columns are the
// gradients of u and v on the surface, scaled by a common factor; B is flipped to glTF's image-up.
mat3 cotangentFrame(vec3 N, vec3 p, vec2 uv) {
  vec3 dp1 = dFdx(p), dp2 = screenDy(p);
  vec2 duv1 = dFdx(uv), duv2 = screenDy(uv);
  vec3 dp2perp = cross(dp2, N), dp1perp = cross(N, dp1);
  vec3 T = dp2perp * duv1.x + dp1perp * duv2.x;
  vec3 B = dp2perp * duv1.y + dp1perp * duv2.y;
  float scale = inversesqrt(max(max(dot(T, T), dot(B, B)), 1e-30));
  return mat3(T * scale, -B * scale, N);
}

// Mikkelsen 2010 ("Bump Mapping Unparametrized Surfaces on the GPU"): the perturbed normal from the
// screen-space derivatives of position and of the height, no tangents at all.
vec3 surfaceGradientNormal(vec3 N, vec3 p, float h) {
  vec3 sigmaX = dFdx(p), sigmaY = screenDy(p);
  vec3 r1 = cross(sigmaY, N), r2 = cross(N, sigmaX);
  float det = dot(sigmaX, r1);
  float dBs = dFdx(h), dBt = screenDy(h);
#ifdef WRINKLE_DEBUG_FLIP_SCREEN_Y
  // The formula is invariant when both y derivatives flip together; the realistic mistake is a
  // height derivative taken with the other sign than the position's.
  dBt = -dBt;
#endif
  vec3 grad = sign(det) * (dBs * r1 + dBt * r2);
  return abs(det) * N - grad;
}

#endif
