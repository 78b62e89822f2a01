#version 460
// Vertex stage of every forward variant: moves position and the tangent frame to eye space.
#include "wrinkle_shared.h"

layout(set = WRINKLE_SET_FRAME, binding = WRINKLE_BINDING_FRAME, std140) uniform Frame {
  FrameUniforms frame;
};
layout(push_constant, std430) uniform Push { DrawConstants draw; };

layout(location = WRINKLE_LOCATION_POSITION) in vec3 inPosition;
layout(location = WRINKLE_LOCATION_NORMAL) in vec3 inNormal;
#ifdef WRINKLE_UVS
layout(location = WRINKLE_LOCATION_UV) in vec2 inUv;
#endif
#ifdef WRINKLE_TANGENTS
layout(location = WRINKLE_LOCATION_TANGENT) in vec4 inTangent;
#endif

layout(location = 0) out vec3 vPositionView;
layout(location = 1) out vec3 vNormalView;
#ifdef WRINKLE_UVS
layout(location = 2) out vec2 vUv;
#endif
#ifdef WRINKLE_TANGENTS
layout(location = 3) out vec4 vTangentView;
#endif

void main() {
  vec4 positionView = draw.viewFromModel * vec4(inPosition, 1.0);
  vPositionView = positionView.xyz;
  // N by the cofactor matrix (renderer.h, normalMatrix): the inverse transpose up to scale, correct
  // under non-uniform scale, where the model-view is not, and defined for singular matrices too.
  mat3 normalFromModel = mat3(draw.normalFromModel0.xyz, draw.normalFromModel1.xyz,
                              draw.normalFromModel2.xyz);
  vNormalView = normalFromModel * inNormal;
#ifdef WRINKLE_UVS
  vUv = inUv;
#endif
#ifdef WRINKLE_TANGENTS
  // T is a tangent vector: it moves with the model-view itself. A mirroring transform reverses
  // cross(N, T), so the handedness is flipped with it to keep B pointing along -v.
  vTangentView = vec4(mat3(draw.viewFromModel) * inTangent.xyz, inTangent.w * draw.params.x);
#endif
  gl_Position = frame.clipFromView * positionView;
}
