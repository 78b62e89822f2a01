#version 460
// Tessellation control of the displaced variant: every triangle of the coarse mesh is split
// `level` times along each edge and inside (DrawConstants.params.y), the same level everywhere so
// that shared edges match and the surface stays closed.
#include "wrinkle_shared.h"

layout(vertices = 3) out;
layout(push_constant, std430) uniform Push { DrawConstants draw; };

layout(location = 0) in vec2 cornerUv[];
layout(location = 0) out vec2 patchUv[];

void main() {
  patchUv[gl_InvocationID] = cornerUv[gl_InvocationID];
  if (gl_InvocationID == 0) {
    float level = draw.params.y;
    gl_TessLevelOuter[0] = level;
    gl_TessLevelOuter[1] = level;
    gl_TessLevelOuter[2] = level;
    gl_TessLevelInner[0] = level;
  }
}
