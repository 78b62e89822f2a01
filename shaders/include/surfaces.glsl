// The procedural shapes as exact parametric surfaces f(u, v): the GLSL twin of engine/scene/shapes.cpp.
// wrinkle's v grows downward (glTF), so the outward unit normal is n = normalize(f_v x f_u).
#ifndef WRINKLE_SURFACES_GLSL
#define WRINKLE_SURFACES_GLSL

#ifndef WRINKLE_TWO_PI
#define WRINKLE_TWO_PI 6.28318530718
#endif

#include "wrinkle_shared.h"  // WRINKLE_SHAPE_*

struct Surface {
  vec3 p;       // the point f(u, v) (object space)
  vec3 fu, fv;  // tangents f_u, f_v
  vec3 n;       // unit normal
  vec3 nu, nv;  // derivatives of the unit normal
};

// params: plane (width, height), sphere (radius), torus (major R, minor r), cone (radius, height).
Surface evaluateSurface(int shape, vec2 uv, vec4 params) {
  Surface s;
  if (shape == WRINKLE_SHAPE_SPHERE) {
    // phi = 0 (+Z, the default camera) at u = 0.5: the seam is on -Z.
    float r = params.x, phi = WRINKLE_TWO_PI * (uv.x - 0.5), theta = 0.5 * WRINKLE_TWO_PI * uv.y;
    float sp = sin(phi), cp = cos(phi), st = sin(theta), ct = cos(theta);
    s.n = vec3(st * sp, ct, st * cp);
    s.p = r * s.n;
    s.fu = WRINKLE_TWO_PI * r * st * vec3(cp, 0.0, -sp);
    s.fv = 0.5 * WRINKLE_TWO_PI * r * vec3(ct * sp, -st, ct * cp);
    s.nu = s.fu / r;  // n = P / r
    s.nv = s.fv / r;
  } else if (shape == WRINKLE_SHAPE_TORUS) {
    float R = params.x, r = params.y, phi = WRINKLE_TWO_PI * uv.x, theta = WRINKLE_TWO_PI * uv.y;
    vec3 e = vec3(sin(phi), 0.0, cos(phi)), e1 = vec3(cos(phi), 0.0, -sin(phi)), y = vec3(0.0, 1.0, 0.0);
    float st = sin(theta), ct = cos(theta);
    s.n = ct * e - st * y;
    s.p = R * e + r * s.n;
    s.nv = WRINKLE_TWO_PI * (-st * e - ct * y);
    s.fu = WRINKLE_TWO_PI * (R + r * ct) * e1;
    s.fv = r * s.nv;
    s.nu = WRINKLE_TWO_PI * ct * e1;
  } else if (shape == WRINKLE_SHAPE_CONE) {
    float radius = params.x, height = params.y, v = uv.y, phi = WRINKLE_TWO_PI * uv.x;
    vec3 e = vec3(sin(phi), 0.0, cos(phi)), e1 = vec3(cos(phi), 0.0, -sin(phi)), y = vec3(0.0, 1.0, 0.0);
    float slant = sqrt(radius * radius + height * height);
    s.p = v * radius * e + (0.5 - v) * height * y;
    s.fu = WRINKLE_TWO_PI * v * radius * e1;  // zero at the apex
    s.fv = radius * e - height * y;
    s.n = (height * e + radius * y) / slant;
    s.nu = WRINKLE_TWO_PI * height / slant * e1;
    s.nv = vec3(0.0);
  } else {  // plane: x = (u - 0.5) width, y = (0.5 - v) height
    s.p = vec3((uv.x - 0.5) * params.x, (0.5 - uv.y) * params.y, 0.0);
    s.fu = vec3(params.x, 0.0, 0.0);
    s.fv = vec3(0.0, -params.y, 0.0);
    s.n = vec3(0.0, 0.0, 1.0);
    s.nu = vec3(0.0);
    s.nv = vec3(0.0);
  }
  return s;
}

#endif
