// Phong lighting as the lecture writes it:
//   I = ka Ia + kd max(N.L, 0) Il + ks max(R.V, 0)^s Il
// with Blinn-Phong's max(N.H, 0)^s as a switch. kd and ka scale the material's base colour.
// One deviation, on purpose: no specular term where N.L <= 0, so a light behind the surface does
// not draw a highlight on it (the formula alone would at grazing angles).
// Guards (docs/extremes.md): GLSL leaves pow(x, y) undefined for x < 0 and for x = 0 with y <= 0,
// so the base is clamped to [0, 1] and x^0 is 1 for every x (its limit; shininess 0 lights the
// whole lit side with ks); Blinn's half vector is undefined where L = -V, where the highlight term
// is zero (the viewer is behind what the light lights).
#ifndef WRINKLE_LIGHTING_GLSL
#define WRINKLE_LIGHTING_GLSL

#include "precision.glsl"
#include "tangent_frame.glsl"  // safeNormalize

// In the variant's precision (precision.glsl): every vector and coefficient is `real`.
real3 phongLighting(real3 N, real3 V, real3 L, real3 baseColor, real3 Ia, real3 Il, real4 k, bool blinn) {
  real ndotl = dot(N, L);
  real3 color = k.x * Ia * baseColor + k.y * max(ndotl, real(0.0)) * Il * baseColor;
  if (ndotl > real(0.0)) {
    real spec;
    if (blinn) {
      spec = max(dot(N, safeNormalize(L + V, real3(0.0))), real(0.0));
    } else {
      real3 R = reflect(-L, N);  // = 2 (N.L) N - L
      spec = max(dot(R, V), real(0.0));
    }
    spec = min(spec, real(1.0));
    real highlight = k.w > real(0.0) ? (spec > real(0.0) ? pow(spec, k.w) : real(0.0)) : real(1.0);
    color += k.z * highlight * Il;
  }
  return color;
}

#endif
