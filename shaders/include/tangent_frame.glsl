// The per-pixel tangent frame (T, B, N) from the interpolated vertex frame.
// Conventions (glTF): T along +u, B = w * cross(N, T) along -v (image-up), w = +-1 handedness.
#ifndef WRINKLE_TANGENT_FRAME_GLSL
#define WRINKLE_TANGENT_FRAME_GLSL

#include "precision.glsl"

vec3 safeNormalize(vec3 v, vec3 fallback) {
  float len2 = dot(v, v);
  return len2 > 1e-20 ? v * inversesqrt(len2) : fallback;
}
#ifdef WRINKLE_FP16
// In float16_t, dot(v, v) overflows once |v| > 256 and underflows below 1e-4: divide by the largest
// component first, so the squared length lies in [1, 3].
f16vec3 safeNormalize(f16vec3 v, f16vec3 fallback) {
  float16_t m = max(max(abs(v.x), abs(v.y)), abs(v.z));
  if (!(m > float16_t(0.0)) || isinf(m)) return fallback;  // zero, NaN or overflowed input
  f16vec3 u = v / m;
  return u * inversesqrt(dot(u, u));
}
#endif

// Any unit vector perpendicular to unit n (for a frame whose tangent vanished).
real3 anyPerpendicular(real3 n) {
  real3 a = abs(n.x) < real(0.9) ? real3(1.0, 0.0, 0.0) : real3(0.0, 1.0, 0.0);
  return normalize(cross(n, a));
}

// Interpolation shortens N and T and skews T off N, so both are renormalized here and T is made
// orthogonal to N (Gram-Schmidt) before B is rebuilt: the frame is orthonormal per pixel. The sign
// is taken from w's sign because w interpolates between +1 and -1 across a mirror seam. The
// interpolated vectors arrive as float; the frame is built in the variant's precision.
real3x3 tangentFrame(vec3 nInterp, vec4 tInterp, real3 nFallback) {
  real3 N = real3(safeNormalize(nInterp, vec3(nFallback)));
  real3 t = real3(safeNormalize(tInterp.xyz, vec3(0.0)));  // unit before conversion (fp16 range)
  real3 T = safeNormalize(t - N * dot(N, t), anyPerpendicular(N));
  real w = tInterp.w < 0.0 ? real(-1.0) : real(1.0);
  real3 B = w * cross(N, T);
  return real3x3(T, B, N);
}

#endif
