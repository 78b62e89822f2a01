// A compile error on line 4 (for the tests): `heigth` is not declared.
float height(vec2 uv) {
  float h = 0.01 * sin(20.0 * uv.x);
  return heigth;
}
