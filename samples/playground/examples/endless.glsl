// A shader that never finishes (for the tests): the loop's bound depends on the input, so the
// compiler cannot unroll or delete it, and its body has an effect on the result.
float height(vec2 uv) {
  float h = 0.0;
  for (float i = 0.0; i >= 0.0; i += uv.x + 1.0) h += sin(i * uv.y) * 1e-9;
  return h;
}
