// Included from a parent folder; "constants.glsl" lives next to this file, so it only resolves
// relative to the including file, not to the main shader.
#include "constants.glsl"

vec3 helperColor() { return vec3(kHelperRed, 0.25, 0.5); }
