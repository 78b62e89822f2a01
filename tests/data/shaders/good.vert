#version 460
layout(location = 0) in vec3 inPosition;
layout(location = 0) out vec3 outColor;

void main() {
  outColor = inPosition * 0.5 + 0.5;
  gl_Position = vec4(inPosition, 1.0);
}
