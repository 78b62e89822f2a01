// The per-pixel tangent frame (T, B, N) from the interpolated vertex frame.
// Conventions (glTF): T along +u, B = w * cross(N, T) along -v (image-up), w = +-1 handedness.
#ifndef WRINKLE_TANGENT_FRAME_GLSL
#define WRINKLE_TANGENT_FRAME_GLSL

vec3 safeNormalize(vec3 v, vec3 fallback) {
  float len2 = dot(v, v);
  return len2 > 1e-20 ? v * inversesqrt(len2) : fallback;
}

// Any unit vector perpendicular to unit n (for a frame whose tangent vanished).
vec3 anyPerpendicular(vec3 n) {
  vec3 a = abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  return normalize(cross(n, a));
}

// Interpolation shortens N and T and skews T off N, so both are renormalized here and T is made
// orthogonal to N (Gram-Schmidt) before B is rebuilt: the frame is orthonormal per pixel. The sign
// is taken from w's sign because w interpolates between +1 and -1 across a mirror seam.
mat3 tangentFrame(vec3 nInterp, vec4 tInterp, vec3 nFallback) {
  vec3 N = safeNormalize(nInterp, nFallback);
  vec3 T = safeNormalize(tInterp.xyz - N * dot(N, tInterp.xyz), anyPerpendicular(N));
  float w = tInterp.w < 0.0 ? -1.0 : 1.0;
  vec3 B = w * cross(N, T);
  return mat3(T, B, N);
}

#endif
