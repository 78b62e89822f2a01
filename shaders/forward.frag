#version 460
#ifdef WRINKLE_FP16
#extension GL_EXT_shader_explicit_arithmetic_types_float16 : require
#endif
// Fragment stage of the forward pass: shading normal by the variant's bump method, then Phong.
// Defines (set by the engine from what the material needs): WRINKLE_UVS, WRINKLE_TANGENTS,
// WRINKLE_NORMAL_MAP (the texture) with WRINKLE_METHOD_NORMAL_MAP (vertex frame, needs tangents) or
// WRINKLE_METHOD_NORMAL_MAP_COTANGENT (frame from derivatives); WRINKLE_HEIGHT_MAP (the texture)
// with WRINKLE_METHOD_BLINN_HEIGHT (= filter: 0 forward, 1 central, 2 Sobel, 3 gather) or
// WRINKLE_METHOD_SURFACE_GRADIENT; WRINKLE_METHOD_BLINN_ANALYTIC and WRINKLE_METHOD_EXACT (need UVs);
// WRINKLE_BASE_COLOR_TEXTURE (needs UVs),
// WRINKLE_DOUBLE_SIDED, WRINKLE_NORMAL_AOV; WRINKLE_NORMAL_MAP_RG (two-channel map, z rebuilt),
// WRINKLE_SAMPLE_LEVEL0 (the bump texture read at LOD 0), WRINKLE_FP16 (precision.glsl),
// WRINKLE_UV_TRANSFORM (textures placed by KHR_texture_transform; the normal map's frame turns
// and mirrors with its texture: scene/uv_transform.h); WRINKLE_USER_HEIGHT (the height is the
// user's GLSL function, height_shader.glsl: blinn-height and surface-gradient read it in place of
// a height texture, the analytic methods take its reference derivatives; the file may give the
// base colour); WRINKLE_DEBUG_VIEW = WRINKLE_DEBUG_*: what debug_view.glsl writes instead of the
// lit colour (DebugView, scene/scene.h).
#include "wrinkle_shared.h"
#include "precision.glsl"
#include "lighting.glsl"
#include "tangent_frame.glsl"
#ifdef WRINKLE_NORMAL_MAP
#include "normal_decode.glsl"
#endif
#ifdef WRINKLE_USER_HEIGHT
#include "height_shader.glsl"
#endif
#if defined(WRINKLE_DEBUG_VIEW) && WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_ANGLE_ERROR
#define WRINKLE_DEBUG_EXACT  // the view compares N with the exact method's normal
#endif
#if defined(WRINKLE_METHOD_BLINN_ANALYTIC) || defined(WRINKLE_METHOD_EXACT) || \
    defined(WRINKLE_METHOD_BLINN_HEIGHT)
#define WRINKLE_OBJECT_SPACE_BUMP
#endif
#if defined(WRINKLE_OBJECT_SPACE_BUMP) || defined(WRINKLE_DEBUG_EXACT)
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
// The bump texture's sampling: implicit LOD (trilinear), or the top level only.
#ifdef WRINKLE_SAMPLE_LEVEL0
#define sampleBump(s, uv) textureLod(s, uv, 0.0)
#else
#define sampleBump(s, uv) texture(s, uv)
#endif
// A texture's coordinates from the mesh's UV set (rows of its affine map, FrameUniforms).
#ifdef WRINKLE_UV_TRANSFORM
vec2 placeUv(vec4 row0, vec4 row1, vec2 uv) {
  vec3 h = vec3(uv, 1.0);
  return vec2(dot(row0.xyz, h), dot(row1.xyz, h));
}
#else
#define placeUv(row0, row1, uv) (uv)
#endif
#ifdef WRINKLE_NORMAL_MAP
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_NORMAL_MAP) uniform sampler2D normalMap;
// The tangent-space normal at the mesh's uv, in the mesh's tangent frame; false where the texel
// holds no direction. With a texture transform the texel's direction is turned and mirrored into
// the mesh frame (frame.normalFrame), so the relief turns with its texture.
bool normalMapAt(vec2 uv, out real3 n) {
  vec2 texUv = placeUv(frame.normalUv0, frame.normalUv1, uv);
#ifdef WRINKLE_NORMAL_MAP_RG
  n = decodeTangentNormalRg(sampleBump(normalMap, texUv).rg, frame.options.y);
  bool ok = true;
#else
  bool ok = decodeTangentNormal(sampleBump(normalMap, texUv).rgb, frame.options.y, n);
#endif
#ifdef WRINKLE_UV_TRANSFORM
  n.xy = real2x2(mat2(frame.normalFrame.xy, frame.normalFrame.zw)) * n.xy;
#endif
  return ok;
}
#endif
#ifdef WRINKLE_HEIGHT_MAP
layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_HEIGHT_MAP) uniform sampler2D heightMap;
#include "bump_height.glsl"
#elif defined(WRINKLE_USER_HEIGHT)
#define WRINKLE_HEIGHT_FUNCTION height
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

#if defined(WRINKLE_OBJECT_SPACE_BUMP) || defined(WRINKLE_DEBUG_EXACT)
// Object to eye space by the cofactor matrix (renderer.h, normalMatrix).
mat3 normalFromModel() {
  return mat3(draw.normalFromModel0.xyz, draw.normalFromModel1.xyz, draw.normalFromModel2.xyz);
}
Surface surfaceAt(vec2 uv) {
  return evaluateSurface(int(frame.surface.x), uv, vec4(frame.surface.yz, 0.0, 0.0));
}
#endif
#if defined(WRINKLE_METHOD_EXACT) || defined(WRINKLE_DEBUG_EXACT)
// The ground truth: the exact normal of f + phi n at uv, eye space, always float, and unit before
// any conversion (|N~| reaches 1e10 at amplitude 1e3, past fp16's 65504: converted first it would
// overflow to the fallback). Where the surface degenerates (a pole), `fallback`.
vec3 exactNormalAt(vec2 uv, vec3 fallback) {
  vec3 h = evaluateHeight(int(frame.height.x), uv, frame.height.y, frame.height.z);
  return safeNormalize(normalFromModel() * exactDisplacedNormal(surfaceAt(uv), h), fallback);
}
#endif
#ifdef WRINKLE_DEBUG_VIEW
#include "debug_view.glsl"
#endif

void main() {
  // Shading runs in `real` (precision.glsl): float, or float16_t in fp16 variants.
  // Normalized in float before any conversion: eye-space distances and scaled normals may exceed
  // what float16_t can square (256).
  vec3 Vf = safeNormalize(-vPositionView, vec3(0.0, 0.0, 1.0));
  real3 V = real3(Vf);
  // The geometric (interpolated vertex) normal; if interpolation cancelled it, face the viewer.
  real3 N = real3(safeNormalize(vNormalView, Vf));

#ifdef WRINKLE_METHOD_NORMAL_MAP
  real3x3 TBN = tangentFrame(vNormalView, vTangentView, V);
  real3 nTangent;
  if (normalMapAt(vUv, nTangent)) N = normalize(TBN * nTangent);
#endif

#ifdef WRINKLE_METHOD_NORMAL_MAP_COTANGENT
  // Screen-space derivatives in float; the frame is applied in the variant's precision.
  real3x3 frameFromDerivatives = real3x3(cotangentFrame(vec3(N), vPositionView, vUv));
  real3 nCotangent;
  if (normalMapAt(vUv, nCotangent)) N = safeNormalize(frameFromDerivatives * nCotangent, N);
#endif
#ifdef WRINKLE_METHOD_SURFACE_GRADIENT
  // Normalized in float: the unnormalized result scales with |dp/dx|^2 (about 1e-9 at 1080p),
  // under fp16's smallest subnormal (6e-8), so converting it first would flush it to zero.
  N = real3(safeNormalize(surfaceGradientNormal(vec3(N), vPositionView, heightAt(vUv)), vec3(N)));
#endif

#ifdef WRINKLE_METHOD_EXACT
  N = real3(exactNormalAt(vUv, vec3(N)));
#elif defined(WRINKLE_OBJECT_SPACE_BUMP)
#if defined(WRINKLE_METHOD_BLINN_HEIGHT)
  vec3 h = heightWithGradient(vUv, frame.heightMap.zw);  // one texel (a shader height: its step)
#else
  vec3 h = evaluateHeight(int(frame.height.x), vUv, frame.height.y, frame.height.z);
#endif
  // Where the surface degenerates (a pole, where f_u = 0), keep the interpolated normal.
  N = safeNormalize(real3x3(normalFromModel()) * blinnNormal(surfaceAt(vUv), h), N);
#endif

#ifdef WRINKLE_DOUBLE_SIDED
  // A back face is lit as seen from its own side: the whole frame flips, so the perturbed normal
  // is negated (glTF 2.0, material.doubleSided). gl_FrontFacing already accounts for mirroring
  // transforms, whose front face the renderer sets per draw.
  if (!gl_FrontFacing) N = -N;
#endif

#ifdef WRINKLE_DEBUG_VIEW
  writeDebugView(vec3(N), Vf);
  return;
#endif

  vec3 albedo = frame.baseColor.rgb;
#ifdef WRINKLE_BASE_COLOR_TEXTURE
  // sRGB view: sampled in linear light.
  albedo *= texture(baseColorMap, placeUv(frame.baseColorUv0, frame.baseColorUv1, vUv)).rgb;
#endif
#if defined(WRINKLE_USER_HEIGHT) && defined(PLAYGROUND_BASE_COLOR)
  albedo = baseColor(vUv);
#endif

  // A point light on the surface itself has no direction: it then lights along N.
  vec3 L = frame.lightPositionView.w > 0.5
               ? safeNormalize(frame.lightPositionView.xyz - vPositionView, vec3(N))
               : safeNormalize(frame.lightPositionView.xyz, vec3(N));
  real3 color = phongLighting(N, V, real3(L), real3(albedo), real3(frame.ambientColor.rgb),
                              real3(frame.lightColor.rgb), real4(frame.phong), frame.options.x > 0.5);
  outColor = vec4(vec3(color), 1.0);
#ifdef WRINKLE_NORMAL_AOV
  // Normalized again in float: a float16_t N is unit only to fp16's rounding (|N| off by up to
  // 4e-4), and users take acos(dot()) of two AOVs.
  outNormal = vec4(normalize(vec3(N)), 1.0);
#endif
}
