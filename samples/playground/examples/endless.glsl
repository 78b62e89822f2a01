// A shader that does not finish within any deadline the playground takes (for the tests).
// lavapipe ends every shader invocation after 65,535 loop iterations, counted over all its loops
// together, so neither a longer loop nor nested ones run longer. The time is in the body instead:
// 128 dependent sines an iteration (written out, so no loop to count), about 8.4 million per
// pixel, hours at 256x256 on two cores. The loop's bound depends on the input and the result on
// every sine, so the compiler can neither unroll the loop nor drop it.
#define X2(s) s s
#define X8(s) X2(X2(X2(s)))
#define X128(s) X2(X8(X8(s)))

float height(vec2 uv) {
  float h = uv.x;
  for (float i = 0.0; i >= 0.0; i += uv.x + 1.0) {
    X128(h = sin(h + uv.y);)
  }
  return 1e-9 * h;
}
