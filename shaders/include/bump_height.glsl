// Bumps from a height texture: Blinn's derivatives by finite differences on the texel grid, and
// Mikkelsen's surface gradient from screen-space derivatives. Include after declaring `frame`
// (FrameUniforms) and `heightMap` (sampler2D): phi = frame.heightMap.y + frame.heightMap.x * t.
#ifndef WRINKLE_BUMP_HEIGHT_GLSL
#define WRINKLE_BUMP_HEIGHT_GLSL

float heightAt(vec2 uv) { return frame.heightMap.y + frame.heightMap.x * texture(heightMap, uv).r; }

#ifdef WRINKLE_METHOD_BLINN_HEIGHT
// (phi, phi_u, phi_v) in uv units: forward differences (3 taps, biased by half a texel), central
// (4 taps), or Sobel (9 taps, smoothed across the difference direction). The chain rule through the
// uv scale is the division by the texel size in uv.
vec3 heightWithGradient(vec2 uv) {
  vec2 t = frame.heightMap.zw;
  float h = heightAt(uv);
#if WRINKLE_METHOD_BLINN_HEIGHT == 0
  return vec3(h, (heightAt(uv + vec2(t.x, 0.0)) - h) / t.x, (heightAt(uv + vec2(0.0, t.y)) - h) / t.y);
#elif WRINKLE_METHOD_BLINN_HEIGHT == 1
  float du = heightAt(uv + vec2(t.x, 0.0)) - heightAt(uv - vec2(t.x, 0.0));
  float dv = heightAt(uv + vec2(0.0, t.y)) - heightAt(uv - vec2(0.0, t.y));
  return vec3(h, du / (2.0 * t.x), dv / (2.0 * t.y));
#else
  float s[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) s[j * 3 + i] = heightAt(uv + vec2(float(i - 1) * t.x, float(j - 1) * t.y));
  // Weights 1 2 1 across, -1 0 1 along: sum of weights times a unit ramp is 8 texels.
  float du = (s[2] + 2.0 * s[5] + s[8]) - (s[0] + 2.0 * s[3] + s[6]);
  float dv = (s[6] + 2.0 * s[7] + s[8]) - (s[0] + 2.0 * s[1] + s[2]);
  return vec3(h, du / (8.0 * t.x), dv / (8.0 * t.y));
#endif
}
#endif

#endif
