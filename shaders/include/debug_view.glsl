// The debug views (DebugView, scene/scene.h): what forward.frag writes instead of the lit colour
// when WRINKLE_DEBUG_VIEW is defined. The colour holds the shown value v in [0, 1] as the sRGB code
// round(255 v): it is written as linear light, so the target's sRGB encoding gives back v. The
// normal AOV, when on, holds the raw value.
#ifndef WRINKLE_DEBUG_VIEW_GLSL
#define WRINKLE_DEBUG_VIEW_GLSL

// The linear value whose sRGB encoding is v (IEC 61966-2-1).
vec3 srgbToLinear(vec3 v) {
  vec3 low = v / 12.92;
  vec3 high = pow((v + 0.055) / 1.055, vec3(2.4));
  return mix(high, low, lessThanEqual(v, vec3(0.04045)));
}

// The heat map at t in [0, 1] (clamped), as codes / 255: linear between the five stops of
// wrinkle_shared.h, as image/normal_error.h's heatColor() on the CPU.
vec3 heatColor(float t) {
  const vec3 stops[5] = vec3[](vec3(WRINKLE_HEAT_STOP0), vec3(WRINKLE_HEAT_STOP1), vec3(WRINKLE_HEAT_STOP2),
                               vec3(WRINKLE_HEAT_STOP3), vec3(WRINKLE_HEAT_STOP4));
  float x = clamp(t, 0.0, 1.0) * 4.0;
  int i = min(int(x), 3);
  return mix(stops[i], stops[i + 1], x - float(i)) / 255.0;
}

// N: the shading normal as drawn (after the double-sided flip); V: towards the eye.
void writeDebugView(vec3 N, vec3 V) {
  vec3 raw = vec3(0.0);
  vec3 shown = vec3(0.0);
#if WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_SHADING_NORMAL
  raw = normalize(N);
  shown = raw * 0.5 + 0.5;
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_GEOMETRIC_NORMAL
  raw = safeNormalize(vNormalView, V);
  shown = raw * 0.5 + 0.5;
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_TANGENT || WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_BITANGENT
  real3x3 TBN = tangentFrame(vNormalView, vTangentView, real3(V));
  raw = normalize(vec3(TBN[WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_TANGENT ? 0 : 1]));
  shown = raw * 0.5 + 0.5;
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_HANDEDNESS
  float w = vTangentView.w < 0.0 ? -1.0 : 1.0;  // as tangentFrame() takes it
  raw = vec3(w, 0.0, 0.0);
  shown = w > 0.0 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_UV
  raw = vec3(vUv, 0.0);
  shown = clamp(raw, 0.0, 1.0);
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_NORMAL_TEXTURE
  vec4 texel = sampleBump(normalMap, placeUv(frame.normalUv0, frame.normalUv1, vUv));
#ifdef WRINKLE_NORMAL_MAP_RG
  raw = vec3(texel.rg, 0.0);
#else
  raw = texel.rgb;
#endif
  shown = raw;
#elif WRINKLE_DEBUG_VIEW == WRINKLE_DEBUG_ANGLE_ERROR
  vec3 exact = exactNormalAt(vUv, N);
#ifdef WRINKLE_DOUBLE_SIDED
  if (!gl_FrontFacing) exact = -exact;  // flipped as N was
#endif
  vec3 n = normalize(N);
  // atan2 of |sin| and cos: accurate at small angles, where acos(dot) loses half the digits.
  float angle = degrees(atan(length(cross(n, exact)), dot(n, exact)));
  raw = vec3(angle, 0.0, 0.0);
  shown = heatColor(angle / frame.options.z);
#endif
  outColor = vec4(srgbToLinear(clamp(shown, 0.0, 1.0)), 1.0);
#ifdef WRINKLE_NORMAL_AOV
  outNormal = vec4(raw, 1.0);
#endif
}

#endif
