#version 460
// Vertex stage of the tessellated displaced variant: the patch corners carry only their (u, v); the
// evaluation stage (displace.tese) builds the surface from them.
#include "wrinkle_shared.h"

layout(location = WRINKLE_LOCATION_UV) in vec2 inUv;
layout(location = 0) out vec2 cornerUv;

void main() { cornerUv = inUv; }
