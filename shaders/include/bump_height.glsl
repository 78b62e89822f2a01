// Bumps from a height: Blinn's derivatives by finite differences on the texel grid, Mikkelsen's
// surface gradient from screen-space derivatives, and the tangent-space normal a bake stores.
// The height is a texture unless the includer names its own `float f(vec2 uv)` in
// WRINKLE_HEIGHT_FUNCTION (the playground: the user's height()). For the texture, include after
// declaring `frame` (FrameUniforms), `heightMap` (sampler2D) and sampleBump() (forward.frag: the
// variant's sampling): phi = frame.heightMap.y + frame.heightMap.x * t.
#ifndef WRINKLE_BUMP_HEIGHT_GLSL
#define WRINKLE_BUMP_HEIGHT_GLSL

#ifndef WRINKLE_HEIGHT_FUNCTION
float heightAt(vec2 uv) { return frame.heightMap.y + frame.heightMap.x * sampleBump(heightMap, uv).r; }
#define WRINKLE_HEIGHT_FUNCTION heightAt
#define WRINKLE_HEIGHT_TEXTURE
#else
#define heightAt WRINKLE_HEIGHT_FUNCTION
#endif

#ifdef WRINKLE_METHOD_BLINN_HEIGHT
// (phi, phi_u, phi_v) in uv units, with steps t in u and v (a texel): forward differences (3 taps,
// biased by half a step), central (4 taps; phi itself is a fifth, which Blinn's N + D does not read
// and the compiler drops), Sobel (8 taps, smoothed across the difference direction), or gather (one
// textureGather: the exact derivative of the bilinear interpolant of the 2x2 texels around uv; the
// texture only). The chain rule through the uv scale is the division by the step.
// Central differences of the height texture are one tap: the engine uploads them, taken once on
// the texel grid, in place of the heights (heightGradientImage(), scene/height.h: rgb = half the
// differences along x and y, and the height), and the bilinear sample of those is the 4-tap
// central difference of the bilinear height. WRINKLE_HEIGHT_TAPS (float height maps, and a test's
// switch) keeps the four taps.
vec3 heightWithGradient(vec2 uv, vec2 t) {
#if WRINKLE_METHOD_BLINN_HEIGHT == WRINKLE_HEIGHT_FILTER_CENTRAL && defined(WRINKLE_HEIGHT_TEXTURE) && \
    !defined(WRINKLE_HEIGHT_TAPS)
  vec3 g = sampleBump(heightMap, uv).rgb;
  return vec3(frame.heightMap.y + frame.heightMap.x * g.b, frame.heightMap.x * g.r / t.x,
              frame.heightMap.x * g.g / t.y);
#elif WRINKLE_METHOD_BLINN_HEIGHT == WRINKLE_HEIGHT_FILTER_GATHER
  // Texels (i0, j0) .. (i1, j1) around uv, with (a, b) the bilinear weights; the gather's order is
  // x = (i0, j1), y = (i1, j1), z = (i1, j0), w = (i0, j0) (Vulkan, "Texel Gathering").
  // h(a, b) = lerp(lerp(w, z, a), lerp(x, y, a), b), so dh/da = lerp(z - w, y - x, b) and
  // dh/db = lerp(x - w, y - z, a), per texel; a and b are the sampler's own weights.
  // The footprint is chosen here, not left to the sampler's sub-texel rounding: the gather is taken
  // at the centre of the 2x2 block (a texel corner), where its choice is unambiguous.
  vec2 size = vec2(textureSize(heightMap, 0));
  vec2 f = uv * size - 0.5, i0 = floor(f), ab = f - i0;
  vec4 g = frame.heightMap.x * textureGather(heightMap, (i0 + 1.0) / size, 0);
  float dha = mix(g.z - g.w, g.y - g.x, ab.y);
  float dhb = mix(g.x - g.w, g.y - g.z, ab.x);
  float hb = frame.heightMap.y + mix(mix(g.w, g.z, ab.x), mix(g.x, g.y, ab.x), ab.y);
  return vec3(hb, dha * size.x, dhb * size.y);
#else
  float h = WRINKLE_HEIGHT_FUNCTION(uv);
#if WRINKLE_METHOD_BLINN_HEIGHT == WRINKLE_HEIGHT_FILTER_FORWARD
  return vec3(h, (WRINKLE_HEIGHT_FUNCTION(uv + vec2(t.x, 0.0)) - h) / t.x,
              (WRINKLE_HEIGHT_FUNCTION(uv + vec2(0.0, t.y)) - h) / t.y);
#elif WRINKLE_METHOD_BLINN_HEIGHT == WRINKLE_HEIGHT_FILTER_CENTRAL
  float du = WRINKLE_HEIGHT_FUNCTION(uv + vec2(t.x, 0.0)) - WRINKLE_HEIGHT_FUNCTION(uv - vec2(t.x, 0.0));
  float dv = WRINKLE_HEIGHT_FUNCTION(uv + vec2(0.0, t.y)) - WRINKLE_HEIGHT_FUNCTION(uv - vec2(0.0, t.y));
  return vec3(h, du / (2.0 * t.x), dv / (2.0 * t.y));
#else
  float s[9];
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      s[j * 3 + i] = WRINKLE_HEIGHT_FUNCTION(uv + vec2(float(i - 1) * t.x, float(j - 1) * t.y));
  // Weights 1 2 1 across, -1 0 1 along: sum of weights times a unit ramp is 8 texels.
  float du = (s[2] + 2.0 * s[5] + s[8]) - (s[0] + 2.0 * s[3] + s[6]);
  float dv = (s[6] + 2.0 * s[7] + s[8]) - (s[0] + 2.0 * s[1] + s[2]);
  return vec3(h, du / (8.0 * t.x), dv / (8.0 * t.y));
#endif
#endif
}
#endif

// The tangent-space normal of a height whose gradient per unit of uv is `gradientUv`, on a surface
// where one unit of u (v) is unitSize.x (.y) long: what the engine's bake stores (geometry/bake.h,
// scene/height.h): x along +u, y image-up (along -v), n = normalize(-dphi/dx, -dphi/dy, 1).
vec3 tangentNormalFromGradient(vec2 gradientUv, vec2 unitSize) {
  return normalize(vec3(-gradientUv.x / unitSize.x, gradientUv.y / unitSize.y, 1.0));
}

#endif
