#version 460
// Fragment stage of the forward pass: shading normal by the variant's bump method, then Phong.
// Defines (set by the engine from what the material needs): WRINKLE_UVS, WRINKLE_TANGENTS,
// WRINKLE_NORMAL_MAP (the texture) with WRINKLE_METHOD_NORMAL_MAP (vertex frame, needs tangents) or
// WRINKLE_METHOD_NORMAL_MAP_COTANGENT (frame from derivatives); WRINKLE_HEIGHT_MAP (the texture)
// with WRINKLE_METHOD_BLINN_HEIGHT (= filter: 0 forward, 1 central, 2 Sobel) or
// WRINKLE_METHOD_SURFACE_GRADIENT; WRINKLE_METHOD_BLINN_ANALYTIC and WRINKLE_METHOD_EXACT (need UVs);
// WRINKLE_BASE_COLOR_TEXTURE (needs UVs),
// WRINKLE_DOUBLE_SIDED, WRINKLE_NORMAL_AOV.
#include "wrinkle_shared.h"
#include "lighting.glsl"
#include "tangent_frame.glsl"
#ifdef WRINKLE_NORMAL_MAP
#include "normal_decode.glsl"
#endif
#if defined(WRINKLE_METHOD_BLINN_ANALYTIC) || defined(WRINKLE_METHOD_EXACT) || \
    defined(WRINKLE_METHOD_BLINN_HEIGHT)
#define WRINKLE_OBJECT_SPACE_BUMP
#include "bump_analytic.glsl"
#include "heights.glsl"
layout(push_constant, std430) uniform Push { DrawConstants draw; };
#endif
#if defined(WRINKLE_METHOD_NORMAL_MAP_COTANGENT) || defined(WRINKLE_METHOD_SURFACE_GRADIENT)
#include "screen_derivatives.glsl"
#endif

layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_FRAME, std140) uniform Frame {
  FrameUniforms frame;
};
#ifdef WRINKLE_NORMAL_MAP
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_NORMAL_MAP) uniform sampler2D normalMap;
#endif
#ifdef WRINKLE_HEIGHT_MAP
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_HEIGHT_MAP) uniform sampler2D heightMap;
#include "bump_height.glsl"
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

#ifdef WRINKLE_METHOD_NORMAL_MAP_COTANGENT
  mat3 frameFromDerivatives = cotangentFrame(N, vPositionView, vUv);
  vec3 nCotangent;
  if (decodeTangentNormal(texture(normalMap, vUv).rgb, frame.options.y, nCotangent))
    N = safeNormalize(frameFromDerivatives * nCotangent, N);
#endif
#ifdef WRINKLE_METHOD_SURFACE_GRADIENT
  N = safeNormalize(surfaceGradientNormal(N, vPositionView, heightAt(vUv)), N);
#endif

#ifdef WRINKLE_OBJECT_SPACE_BUMP
  Surface surface = evaluateSurface(int(frame.surface.x), vUv, vec4(frame.surface.yz, 0.0, 0.0));
#if defined(WRINKLE_METHOD_BLINN_HEIGHT)
  vec3 h = heightWithGradient(vUv);
#else
  vec3 h = evaluateHeight(int(frame.height.x), vUv, frame.height.y, frame.height.z);
#endif
#ifdef WRINKLE_METHOD_EXACT
  vec3 nObject = exactDisplacedNormal(surface, h);
#else
  vec3 nObject = blinnNormal(surface, h);
#endif
  // Object to eye space by the inverse transpose; where the surface degenerates (a pole, where
  // f_u = 0), keep the interpolated normal.
  mat3 normalFromModel = mat3(draw.normalFromModel0.xyz, draw.normalFromModel1.xyz,
                              draw.normalFromModel2.xyz);
  N = safeNormalize(normalFromModel * nObject, N);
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
