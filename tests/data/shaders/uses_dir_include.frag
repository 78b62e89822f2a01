#version 460
// "constants.glsl" is not next to this file: it is found only through an include folder.
#include "constants.glsl"
layout(location = 0) out vec4 outColor;

void main() { outColor = vec4(kHelperRed); }
