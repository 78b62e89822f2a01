// Bricks: mortar grooves between offset rows, with a colour of their own.
#define PLAYGROUND_BASE_COLOR

const vec2 kBricks = vec2(6.0, 12.0);  // bricks per unit of u and of v

vec2 brickCell(vec2 uv, out vec2 id) {
  vec2 p = uv * kBricks;
  p.x += 0.5 * step(1.0, mod(floor(p.y), 2.0));  // every other row shifted by half a brick
  id = floor(p);
  return fract(p);
}

float height(vec2 uv) {
  vec2 id;
  vec2 f = brickCell(uv, id);
  // Distance to the nearest mortar line, in cell units; the groove is smoothstepped so central
  // differences see a slope, not a step.
  vec2 d = min(f, 1.0 - f) * vec2(1.0, 0.5);
  float edge = min(d.x, d.y);
  return 0.004 * smoothstep(0.0, 0.04, edge);
}

vec3 baseColor(vec2 uv) {
  vec2 id;
  vec2 f = brickCell(uv, id);
  vec2 d = min(f, 1.0 - f) * vec2(1.0, 0.5);
  float tint = fract(sin(dot(id, vec2(12.9898, 78.233))) * 43758.5453);
  vec3 brick = mix(vec3(0.45, 0.12, 0.07), vec3(0.62, 0.25, 0.12), tint);
  return min(d.x, d.y) < 0.03 ? vec3(0.55, 0.53, 0.5) : brick;
}
