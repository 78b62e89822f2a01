// Small round pebbles, 24 per unit of u and v: a bump every 1/24 uv. Displaced by tessellation
// with --displaced-segments 32 (a 16x16 coarse mesh split twice per edge) there are fewer than two
// vertices per pebble and the bumps are lost; at the default 256 (32 x level 8) they stand.
// Try: --method displaced --displaced-segments 32, then 256.
float height(vec2 uv) {
  vec2 p = fract(24.0 * uv) - 0.5;
  return 0.012 * exp(-dot(p, p) / (2.0 * 0.15 * 0.15));
}
