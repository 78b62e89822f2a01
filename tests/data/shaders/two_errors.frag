#version 460
#extension GL_GOOGLE_include_directive : require
layout(location = 0) out vec4 outColor;

void main() {
  float a = firstUndeclared;
  float b = 1.0;
  outColor = vec4(a, b, secondUndeclared, 1.0);
}
