// Phong lighting as the lecture writes it:
//   I = ka Ia + kd max(N.L, 0) Il + ks max(R.V, 0)^s Il
// with Blinn-Phong's max(N.H, 0)^s as a switch. kd and ka scale the material's base colour.
// One deviation, on purpose: no specular term where N.L <= 0, so a light behind the surface does
// not draw a highlight on it (the formula alone would at grazing angles).
#ifndef WRINKLE_LIGHTING_GLSL
#define WRINKLE_LIGHTING_GLSL

vec3 phongLighting(vec3 N, vec3 V, vec3 L, vec3 baseColor, vec3 Ia, vec3 Il, vec4 k, bool blinn) {
  float ndotl = dot(N, L);
  vec3 color = k.x * Ia * baseColor + k.y * max(ndotl, 0.0) * Il * baseColor;
  if (ndotl > 0.0) {
    float spec;
    if (blinn) {
      spec = max(dot(N, normalize(L + V)), 0.0);
    } else {
      vec3 R = reflect(-L, N);  // = 2 (N.L) N - L
      spec = max(dot(R, V), 0.0);
    }
    color += k.z * pow(spec, k.w) * Il;
  }
  return color;
}

#endif
