// A height whose exact normal is known in closed form (tests/window/playground_error.sh computes
// it on the CPU): phi = A (sin 2 pi f u + 0.5 sin 2 pi g v), A = 0.01, f = 4, g = 3.
float height(vec2 uv) {
  const float twoPi = 6.28318530718;
  return 0.01 * (sin(twoPi * 4.0 * uv.x) + 0.5 * sin(twoPi * 3.0 * uv.y));
}
