#version 460
// The playground's fragment stage: the user's `float height(vec2 uv)` (in surface units, like
// wrinkle's HeightDesc) bumps the shape. The bump is the engine's own (shaders/include): central
// differences of the height in uv (bump_height.glsl, as `--height-filter central` takes them),
// the tangent-space normal a bake stores (tangentNormalFromGradient), moved by the vertex tangent
// frame (tangent_frame.glsl) and Phong-lit (lighting.glsl) exactly like the forward pass.
// The user's file may also `#define PLAYGROUND_BASE_COLOR` and define `vec3 baseColor(vec2 uv)`
// (linear rgb).
#include "wrinkle_shared.h"
#include "lighting.glsl"
#include "tangent_frame.glsl"

layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_FRAME, std140) uniform Frame {
  FrameUniforms frame;
};
// x = surface units per unit of u, y = per unit of v, z = the difference step in uv.
layout(set = WRINKLE_SET_FRAME, binding = 1, std140) uniform Playground { vec4 surface; } pg;

layout(location = 0) in vec3 vPositionView;
layout(location = 1) in vec3 vNormalView;
layout(location = 2) in vec2 vUv;
layout(location = 3) in vec4 vTangentView;

layout(location = 0) out vec4 outColor;

// What the user's file must define, declared first: a file without it then fails at the link
// with "No function definition (body) found: height(vf2;", which the playground turns into a
// message about the user's file instead of an error on a line of this one.
float height(vec2 uv);

// The playground replaces the next line with an #include of the user's file, so glslang itself
// reports errors there with the user's file name and line.
#include "PLAYGROUND_USER_FILE"

#ifdef PLAYGROUND_BASE_COLOR
vec3 baseColor(vec2 uv);
#endif

#define WRINKLE_HEIGHT_FUNCTION height
#define WRINKLE_METHOD_BLINN_HEIGHT 1  // heightWithGradient's central differences
#include "bump_height.glsl"

void main() {
  vec3 V = safeNormalize(-vPositionView, vec3(0.0, 0.0, 1.0));
  mat3 TBN = tangentFrame(vNormalView, vTangentView, V);
  vec3 h = heightWithGradient(vUv, vec2(pg.surface.z));
  vec3 N = safeNormalize(TBN * tangentNormalFromGradient(h.yz, pg.surface.xy), V);

  vec3 base = frame.baseColor.rgb;
#ifdef PLAYGROUND_BASE_COLOR
  base = baseColor(vUv);
#endif
  vec3 L = frame.lightPositionView.w > 0.5 ? normalize(frame.lightPositionView.xyz - vPositionView)
                                           : normalize(frame.lightPositionView.xyz);
  outColor = vec4(phongLighting(N, V, L, base, frame.ambientColor.rgb, frame.lightColor.rgb,
                                frame.phong, frame.options.x > 0.5), 1.0);
}
