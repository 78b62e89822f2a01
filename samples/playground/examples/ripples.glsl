// Concentric ripples around the centre of the uv square, fading outwards.
// Edit and save: the playground recompiles and redraws.
float height(vec2 uv) {
  float r = length(uv - vec2(0.5));
  return 0.006 * sin(60.0 * r) * exp(-3.0 * r);
}
