#version 460
// Tessellation evaluation of the displaced variant: the real displaced surface f + phi n, built on
// the GPU. Each generated vertex interpolates (u, v) from the patch corners, evaluates the exact
// surface and height there (surfaces.glsl, heights.glsl), moves to f + phi n and takes the exact
// normal of the displaced surface, as the CPU's dense mesh does (procedural_scene.cpp). The
// fragment stage then shades the interpolated vertex normal (or, for the exact reference on this
// geometry, recomputes the exact normal at the interpolated (u, v)).
#include "wrinkle_shared.h"
#include "bump_analytic.glsl"
#include "heights.glsl"

// The corners (in the mesh's counter-clockwise order) sit at gl_TessCoord (1,0,0), (0,1,0), (0,0,1);
// in that domain the mesh's orientation is the one the tessellator calls clockwise (checked: with
// ccw the front faces are culled).
layout(triangles, equal_spacing, cw) in;

layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_FRAME, std140) uniform Frame {
  FrameUniforms frame;
};
layout(push_constant, std430) uniform Push { DrawConstants draw; };

layout(location = 0) in vec2 patchUv[];
layout(location = 0) out vec3 vPositionView;
layout(location = 1) out vec3 vNormalView;
#ifdef WRINKLE_UVS
layout(location = 2) out vec2 vUv;
#endif

void main() {
  // precise: no reassociation, so patches sharing an edge compute its points alike (on an edge one
  // weight is exactly 0). Bit-equal edge points also need the tessellator's own coordinates to match
  // across the edge, which Vulkan does not promise.
  precise vec2 uv = gl_TessCoord.x * patchUv[0] + gl_TessCoord.y * patchUv[1] + gl_TessCoord.z * patchUv[2];
  Surface s = evaluateSurface(int(frame.surface.x), uv, vec4(frame.surface.yz, 0.0, 0.0));
  vec3 h = evaluateHeight(int(frame.height.x), uv, frame.height.y, frame.height.z);
  vec3 n = exactDisplacedNormal(s, h);
  // Where the displaced surface degenerates (a pole), the undisplaced normal.
  n = dot(n, n) > 1e-20 ? normalize(n) : s.n;
  vec4 positionView = draw.viewFromModel * vec4(s.p + h.x * s.n, 1.0);
  vPositionView = positionView.xyz;
  mat3 normalFromModel = mat3(draw.normalFromModel0.xyz, draw.normalFromModel1.xyz,
                              draw.normalFromModel2.xyz);
  vNormalView = normalFromModel * n;
#ifdef WRINKLE_UVS
  vUv = uv;
#endif
  gl_Position = frame.clipFromView * positionView;
}
