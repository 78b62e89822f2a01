#version 460
// Fragment stage of the forward pass: shading normal by the variant's bump method, then Phong.
// Defines (set by the engine from what the material needs): WRINKLE_UVS, WRINKLE_TANGENTS,
// WRINKLE_METHOD_NORMAL_MAP (needs both), WRINKLE_BASE_COLOR_TEXTURE (needs UVs),
// WRINKLE_DOUBLE_SIDED, WRINKLE_NORMAL_AOV.
#include "wrinkle_shared.h"
#include "lighting.glsl"
#include "tangent_frame.glsl"
#ifdef WRINKLE_METHOD_NORMAL_MAP
#include "normal_decode.glsl"
#endif

layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_FRAME, std140) uniform Frame {
  FrameUniforms frame;
};
#ifdef WRINKLE_METHOD_NORMAL_MAP
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_NORMAL_MAP) uniform sampler2D normalMap;
#endif
#ifdef WRINKLE_BASE_COLOR_TEXTURE
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_BASE_COLOR) uniform sampler2D baseColorMap;
#endif

layout(location = 0) in vec3 vPositionView;
layout(location = 1) in vec3 vNormalView;
#ifdef WRINKLE_UVS
layout(location = 2) in vec2 vUv;
#endif
#ifdef WRINKLE_TANGENTS
layout(location = 3) in vec4 vTangentView;
#endif

layout(location = 0) out vec4 outColor;
#ifdef WRINKLE_NORMAL_AOV
layout(location = 1) out vec4 outNormal;
#endif

void main() {
  vec3 V = safeNormalize(-vPositionView, vec3(0.0, 0.0, 1.0));
  // The geometric (interpolated vertex) normal; if interpolation cancelled it, face the viewer.
  vec3 N = safeNormalize(vNormalView, V);

#ifdef WRINKLE_METHOD_NORMAL_MAP
  mat3 TBN = tangentFrame(vNormalView, vTangentView, V);
  vec3 nTangent;
  if (decodeTangentNormal(texture(normalMap, vUv).rgb, frame.options.y, nTangent))
    N = normalize(TBN * nTangent);
#endif

#ifdef WRINKLE_DOUBLE_SIDED
  // A back face is lit as seen from its own side: the whole frame flips, so the perturbed normal
  // is negated (glTF 2.0, material.doubleSided). gl_FrontFacing already accounts for mirroring
  // transforms, whose front face the renderer sets per draw.
  if (!gl_FrontFacing) N = -N;
#endif

  vec3 baseColor = frame.baseColor.rgb;
#ifdef WRINKLE_BASE_COLOR_TEXTURE
  baseColor *= texture(baseColorMap, vUv).rgb;  // sRGB view: sampled in linear light
#endif

  vec3 L = frame.lightPositionView.w > 0.5 ? normalize(frame.lightPositionView.xyz - vPositionView)
                                           : normalize(frame.lightPositionView.xyz);
  vec3 color = phongLighting(N, V, L, baseColor, frame.ambientColor.rgb,
                             frame.lightColor.rgb, frame.phong, frame.options.x > 0.5);
  outColor = vec4(color, 1.0);
#ifdef WRINKLE_NORMAL_AOV
  outNormal = vec4(N, 1.0);
#endif
}
