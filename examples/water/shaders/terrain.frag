#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
layout(location = 0) in vec3 worldPosition;
layout(location = 0) out vec4 color;
void main() {
  vec3 n = terrainNormalAt(worldPosition.xz);
  color = vec4(toneMap(shadeTerrain(worldPosition, n)), 1.0);
}
