// The shading stage's arithmetic type. `real` is float, or float16_t where the variant defines
// WRINKLE_FP16 (shaderFloat16; the including stage enables GL_EXT_shader_explicit_arithmetic_types_
// float16 right after #version, where #extension must stand). Only the normal's construction and
// Phong use it: the inputs (varyings, texels, the analytic height and surface) stay float.
#ifndef WRINKLE_PRECISION_GLSL
#define WRINKLE_PRECISION_GLSL

#ifdef WRINKLE_FP16
#define real float16_t
#define real2 f16vec2
#define real3 f16vec3
#define real4 f16vec4
#define real3x3 f16mat3
#define real2x2 f16mat2
// The smallest squared length normalized: fp16's normal range starts at 6.1e-5, and below 1e-6
// inversesqrt() overflows past 65504.
const real kTinyLength2 = real(1e-6);
#else
#define real float
#define real2 vec2
#define real3 vec3
#define real4 vec4
#define real3x3 mat3
#define real2x2 mat2
const real kTinyLength2 = 1e-20;
#endif

#endif
