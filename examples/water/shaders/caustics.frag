#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
layout(location = 0) in vec3 flatHit;
layout(location = 1) in vec3 wavyHit;
layout(location = 0) out float light;
void main() {
  float flatArea = length(dFdx(flatHit.xz)) * length(dFdy(flatHit.xz));
  float wavyArea = length(dFdx(wavyHit.xz)) * length(dFdy(wavyHit.xz));
  // Blended additively: overlapping (folded) triangles add their light. Flat water gives exactly 1.
  light = flatArea / max(wavyArea, 1e-12);
  light = mix(1.0, light, u.caustics.x);
  light = min(light, 12.0);
}
