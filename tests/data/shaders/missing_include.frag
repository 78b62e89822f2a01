#version 460

#include "does_not_exist.glsl"
layout(location = 0) out vec4 outColor;

void main() { outColor = vec4(1.0); }
