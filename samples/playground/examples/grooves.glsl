// Fine concentric grooves, like a record's: 100 per unit of radius, 2.56 texels apart in a
// 256x256 normal map. Baked at that size and bilinearly filtered, the map cannot hold them (moire,
// tilts tens of degrees off); blinn-analytic evaluates the function at every pixel and follows
// them. Try: --method normal-map --normal-map-size 256, then --method blinn-analytic.
float height(vec2 uv) {
  float r = length(uv - vec2(0.5));
  return 0.001 * sin(6.28318530718 * 100.0 * r);
}
