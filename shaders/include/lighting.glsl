// Phong lighting as the lecture writes it:
//   I = ka Ia + kd max(N.L, 0) Il + ks max(R.V, 0)^s Il
// with Blinn-Phong's max(N.H, 0)^s as a switch. kd and ka scale the material's base colour.
// One deviation, on purpose: no specular term where N.L <= 0, so a light behind the surface does
// not draw a highlight on it (the formula alone would at grazing angles).
#ifndef WRINKLE_LIGHTING_GLSL
#define WRINKLE_LIGHTING_GLSL

#include "precision.glsl"

// In the variant's precision (precision.glsl): every vector and coefficient is `real`.
real3 phongLighting(real3 N, real3 V, real3 L, real3 baseColor, real3 Ia, real3 Il, real4 k, bool blinn) {
  real ndotl = dot(N, L);
  real3 color = k.x * Ia * baseColor + k.y * max(ndotl, real(0.0)) * Il * baseColor;
  if (ndotl > real(0.0)) {
    real spec;
    if (blinn) {
      spec = max(dot(N, normalize(L + V)), real(0.0));
    } else {
      real3 R = reflect(-L, N);  // = 2 (N.L) N - L
      spec = max(dot(R, V), real(0.0));
    }
    color += k.z * pow(spec, k.w) * Il;
  }
  return color;
}

#endif
