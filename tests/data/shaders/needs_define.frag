#version 460
// Compiles only with TINT defined (a float expression); USE_RED changes the output.
layout(location = 0) out vec4 outColor;

void main() {
#ifdef USE_RED
  outColor = vec4(TINT, 0.0, 0.0, 1.0);
#else
  outColor = vec4(TINT);
#endif
}
