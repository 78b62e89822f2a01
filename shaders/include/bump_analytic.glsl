// Normals of the displaced surface f~ = f + phi n from an analytic height and surface.
// Both work in object space; the caller moves the result to eye space with the normal matrix.
#ifndef WRINKLE_BUMP_ANALYTIC_GLSL
#define WRINKLE_BUMP_ANALYTIC_GLSL

#include "precision.glsl"
#include "surfaces.glsl"

// Blinn 1978: N~ = N + D with N = f_v x f_u and D = phi_u (f_v x n) + phi_v (n x f_u) (wrinkle's
// orientation, v downward). It drops the phi n_u, phi n_v terms of the exact tangents, so it is exact
// on a plane and its error grows with phi times the curvature. h = (phi, phi_u, phi_v).
// In the variant's precision: the surface and the height arrive as float.
// N + D is homogeneous of degree 2 in (f_u, f_v, phi_u, phi_v): they are divided by their largest
// component in float first, so that fp16 holds them (phi_u reaches 1e5 at amplitude 1e3, past
// fp16's 65504) and the result's direction is unchanged.
real3 blinnNormal(Surface s, vec3 h) {
  float m = max(max(max(abs(s.fu.x), abs(s.fu.y)), max(abs(s.fu.z), abs(s.fv.x))),
                max(max(abs(s.fv.y), abs(s.fv.z)), max(abs(h.y), abs(h.z))));
  float k = m > 0.0 ? 1.0 / m : 1.0;
  real3 fu = real3(s.fu * k), fv = real3(s.fv * k), n = real3(s.n);
  h.yz *= k;
  real3 N = cross(fv, fu);
  real3 D = real(h.y) * cross(fv, n) + real(h.z) * cross(n, fu);
  return N + D;
}

// The exact normal: f~_u = f_u + phi_u n + phi n_u (same for v), N~ = f~_v x f~_u.
vec3 exactDisplacedNormal(Surface s, vec3 h) {
  vec3 fu = s.fu + h.y * s.n + h.x * s.nu;
  vec3 fv = s.fv + h.z * s.n + h.x * s.nv;
  return cross(fv, fu);
}

#endif
