#version 460
// One triangle given in pixel coordinates (row 0 at the top), for the rasterization test.
layout(push_constant, std430) uniform Push {
  vec4 p01;       // xy = vertex 0, zw = vertex 1 (pixels)
  vec4 p2Size;    // xy = vertex 2, zw = target size
} pc;

void main() {
  vec2 p = gl_VertexIndex == 0 ? pc.p01.xy : gl_VertexIndex == 1 ? pc.p01.zw : pc.p2Size.xy;
  // The viewport has a negative height, so clip +Y is the top row.
  vec2 ndc = vec2(2.0 * p.x / pc.p2Size.z - 1.0, 1.0 - 2.0 * p.y / pc.p2Size.w);
  gl_Position = vec4(ndc, 0.5, 1.0);
}
