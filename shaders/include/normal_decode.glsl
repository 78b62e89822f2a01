// Tangent-space normal decode (glTF 2.0 specification, material.normalTexture):
//   n = normalize((2 rgb - 1) * vec3(scale, scale, 1))
#ifndef WRINKLE_NORMAL_DECODE_GLSL
#define WRINKLE_NORMAL_DECODE_GLSL

// A texel decoding to (nearly) the zero vector has no direction: (128,128,128) decodes to
// length 0.0068, and normalize() of it amplifies 8-bit noise into an arbitrary normal (or NaN at
// exactly 0). Real unit normals, even box-filtered over mips, stay far above this threshold.
const float kMinDecodedLength = 0.03;

// Returns false (and leaves n alone) when the texel holds no usable direction.
bool decodeTangentNormal(vec3 rgb, float scale, out vec3 n) {
  vec3 v = (2.0 * rgb - 1.0) * vec3(scale, scale, 1.0);
  float len2 = dot(v, v);
  if (!(len2 > kMinDecodedLength * kMinDecodedLength)) return false;  // also catches NaN
  n = v * inversesqrt(len2);
  return true;
}

#endif
