#version 460
#include "sub/broken_helper.glsl"
layout(location = 0) out vec4 outColor;

void main() {
  outColor = vec4(brokenHelper(), 1.0);
}
