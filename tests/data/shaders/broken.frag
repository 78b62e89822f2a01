#version 460
// Test data: line 7 uses an undeclared identifier; tests check "broken.frag:7:".
layout(location = 0) in vec3 inColor;
layout(location = 0) out vec4 outColor;

void main() {
  outColor = vec4(inColor * notDeclaredAnywhere, 1.0);
}
