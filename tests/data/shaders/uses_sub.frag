#version 460
// No `#extension GL_GOOGLE_include_directive`: the compiler enables it.
#include "sub/helper.glsl"
layout(location = 0) out vec4 outColor;

void main() {
  outColor = vec4(helperColor(), 1.0);
}
