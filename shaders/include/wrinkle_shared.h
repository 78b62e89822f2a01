// One header read by both C++ and GLSL: the uniform and push-constant layouts and the binding
// numbers. Only vec4 and mat4 members, so std140/std430 and C++ lay them out identically (checked
// with static_assert in engine/render/renderer.cpp).
#ifndef WRINKLE_SHARED_H
#define WRINKLE_SHARED_H

#ifdef __cplusplus
#include <glm/glm.hpp>
namespace wrinkle::gpu {
using vec4 = glm::vec4;
using mat4 = glm::mat4;
#endif

#define WRINKLE_SET_FRAME 0
#define WRINKLE_BINDING_FRAME 0       // FrameUniforms
#define WRINKLE_BINDING_NORMAL_MAP 1  // combined image sampler, only in normal-map variants
#define WRINKLE_BINDING_BASE_COLOR 2  // combined image sampler (sRGB), only with a base colour texture
#define WRINKLE_BINDING_HEIGHT_MAP 3  // combined image sampler, one channel, only in height-map variants

// The numbers shaders read for C++ enums, which are defined from them: HeightFunction
// (scene/height.h) in FrameUniforms.height.x, AnalyticSurface::Kind (scene/scene.h) in
// FrameUniforms.surface.x, HeightFilter (scene/scene.h) as the value of the define
// WRINKLE_METHOD_BLINN_HEIGHT.
#define WRINKLE_HEIGHT_SINES 0
#define WRINKLE_HEIGHT_BUMPS 1
#define WRINKLE_HEIGHT_BRICKS 2
#define WRINKLE_HEIGHT_SHADER 3  // a GLSL file's height(); its variants define WRINKLE_USER_HEIGHT
#define WRINKLE_SHAPE_NONE -1  // no analytic surface: a mesh from a file
#define WRINKLE_SHAPE_PLANE 0
#define WRINKLE_SHAPE_SPHERE 1
#define WRINKLE_SHAPE_TORUS 2
#define WRINKLE_SHAPE_CONE 3
#define WRINKLE_HEIGHT_FILTER_FORWARD 0
#define WRINKLE_HEIGHT_FILTER_CENTRAL 1
#define WRINKLE_HEIGHT_FILTER_SOBEL 2
#define WRINKLE_HEIGHT_FILTER_GATHER 3
// DebugView (scene/scene.h): the value of the define WRINKLE_DEBUG_VIEW (none: not defined).
#define WRINKLE_DEBUG_SHADING_NORMAL 1
#define WRINKLE_DEBUG_GEOMETRIC_NORMAL 2
#define WRINKLE_DEBUG_TANGENT 3
#define WRINKLE_DEBUG_BITANGENT 4
#define WRINKLE_DEBUG_HANDEDNESS 5
#define WRINKLE_DEBUG_UV 6
#define WRINKLE_DEBUG_NORMAL_TEXTURE 7
#define WRINKLE_DEBUG_ANGLE_ERROR 8
// The heat map of angle errors (image/normal_error.h heatColor, the angle-error debug view): sRGB
// codes at 0, 1/4, 1/2, 3/4 and 1 of its full scale (black, purple, red, yellow, white), linear in
// between.
#define WRINKLE_HEAT_STOP0 0, 0, 0
#define WRINKLE_HEAT_STOP1 90, 20, 130
#define WRINKLE_HEAT_STOP2 220, 50, 40
#define WRINKLE_HEAT_STOP3 250, 200, 30
#define WRINKLE_HEAT_STOP4 255, 255, 255

// Vertex attribute locations; a stream exists only when the variant needs it.
#define WRINKLE_LOCATION_POSITION 0
#define WRINKLE_LOCATION_NORMAL 1
#define WRINKLE_LOCATION_UV 2
#define WRINKLE_LOCATION_TANGENT 3

struct FrameUniforms {
  mat4 clipFromView;       // projection (Vulkan depth 0..1; +Y up, flipped by the viewport)
  vec4 lightPositionView;  // eye space: xyz position (w = 1) or direction towards the light (w = 0)
  vec4 lightColor;         // Il, rgb
  vec4 ambientColor;       // Ia, rgb
  vec4 baseColor;          // diffuse (and ambient) reflectance colour, linear rgb
  vec4 phong;              // x = ka, y = kd, z = ks, w = shininess s
  vec4 options;            // x = 1: Blinn-Phong (N.H) instead of Phong (R.V); y = normal-map scale;
                           // z = the angle-error debug view's full scale, in degrees
  vec4 height;             // analytic height: x = WRINKLE_HEIGHT_*, y = amplitude, z = frequency
                           // (WRINKLE_HEIGHT_SHADER: z = the reference derivatives' step in uv)
  vec4 surface;            // analytic surface: x = WRINKLE_SHAPE_*, y, z = its parameters
  vec4 heightMap;          // x = scale, y = offset (phi = y + x t), z, w = texel size in u, v
                           // (WRINKLE_HEIGHT_SHADER: z, w = blinn-height's difference step)
  // Texture placement (KHR_texture_transform), as rows: u' = dot(uv0.xyz, (u, v, 1)), v' likewise
  // with uv1; identity unless the variant defines WRINKLE_UV_TRANSFORM.
  vec4 baseColorUv0;
  vec4 baseColorUv1;
  vec4 normalUv0;
  vec4 normalUv1;
  vec4 normalFrame;        // mat2 (columns xy, zw): texel tangent-plane normal -> mesh frame
};

// Per draw, 128 bytes: lavapipe's maxPushConstantsSize.
struct DrawConstants {
  mat4 viewFromModel;    // model-view: positions, and T and B as tangent vectors
  vec4 normalFromModel0; // columns of the signed cofactor of the model-view 3x3: N (normalMatrix)
  vec4 normalFromModel1;
  vec4 normalFromModel2;
  vec4 params;           // x = sign of det(model-view): a mirroring transform flips handedness;
                         // y = tessellation level (displace.tesc), 0 when not tessellated
};

#ifdef __cplusplus
}  // namespace wrinkle::gpu
#endif
#endif
