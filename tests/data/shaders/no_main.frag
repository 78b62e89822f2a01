#version 460
layout(location = 0) out vec4 outColor;

void notMain() { outColor = vec4(1.0); }
