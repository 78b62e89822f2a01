#version 460
// The playground's fragment stage: the user's `float height(vec2 uv)` (in surface units, like
// wrinkle's HeightDesc) bumps the plane or sphere. The normal comes from central differences of
// the height in uv, turned into slopes per surface unit with the same convention as the engine's
// bake (engine/scene/height.h: x = u * uSize, y = -v * vSize, n = normalize(-dphi/dx, -dphi/dy, 1)), then
// moved by the vertex tangent frame and Phong-lit exactly like the forward pass.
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

// The playground replaces the next line with an #include of the user's file, so glslang itself
// reports errors there with the user's file name and line.
#include "PLAYGROUND_USER_FILE"

void main() {
  vec3 V = safeNormalize(-vPositionView, vec3(0.0, 0.0, 1.0));
  mat3 TBN = tangentFrame(vNormalView, vTangentView, V);
  float e = pg.surface.z;
  float dhdu = (height(vUv + vec2(e, 0.0)) - height(vUv - vec2(e, 0.0))) / (2.0 * e);
  float dhdv = (height(vUv + vec2(0.0, e)) - height(vUv - vec2(0.0, e))) / (2.0 * e);
  vec3 nTangent = normalize(vec3(-dhdu / pg.surface.x, dhdv / pg.surface.y, 1.0));
  vec3 N = safeNormalize(TBN * nTangent, V);

  vec3 base = frame.baseColor.rgb;
#ifdef PLAYGROUND_BASE_COLOR
  base = baseColor(vUv);
#endif
  vec3 L = frame.lightPositionView.w > 0.5 ? normalize(frame.lightPositionView.xyz - vPositionView)
                                           : normalize(frame.lightPositionView.xyz);
  outColor = vec4(phongLighting(N, V, L, base, frame.ambientColor.rgb, frame.lightColor.rgb,
                                frame.phong, frame.options.x > 0.5), 1.0);
}
