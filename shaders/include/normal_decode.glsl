// Tangent-space normal decode (glTF 2.0 specification, material.normalTexture):
//   n = normalize((2 rgb - 1) * vec3(scale, scale, 1))
#ifndef WRINKLE_NORMAL_DECODE_GLSL
#define WRINKLE_NORMAL_DECODE_GLSL

#include "precision.glsl"

// A texel decoding to (nearly) the zero vector has no direction: (128,128,128) decodes to
// length 0.0068, and normalize() of it amplifies 8-bit noise into an arbitrary normal (or NaN at
// exactly 0). Real unit normals, even box-filtered over mips, stay far above this threshold.
const float kMinDecodedLength = 0.03;

// Returns false (and leaves n alone) when the texel holds no usable direction. The texel arrives
// as float; the decode runs in the variant's precision (precision.glsl).
bool decodeTangentNormal(vec3 rgb, float scale, out real3 n) {
  real3 v = (real(2.0) * real3(rgb) - real(1.0)) * real3(scale, scale, 1.0);
  real len2 = dot(v, v);
  if (!(len2 > real(kMinDecodedLength * kMinDecodedLength))) return false;  // also catches NaN
  n = v * inversesqrt(len2);
  return true;
}

// Two-channel maps (RG8) store x, y only; z >= 0 is rebuilt from the unit length before the glTF
// scale applies: n = normalize(scale x, scale y, sqrt(1 - x^2 - y^2)). Every texel has a direction.
real3 decodeTangentNormalRg(vec2 rg, float scale) {
  real2 xy = real(2.0) * real2(rg) - real(1.0);
  real z = sqrt(max(real(1.0) - dot(xy, xy), real(0.0)));
  return safeNormalize(real3(xy * real(scale), z), real3(0.0, 0.0, 1.0));  // scale 0 at z = 0: no direction
}

#endif
