#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
// The terrain: a grid over the square lifted by the terrain texture.
layout(location = 0) in vec2 uv;
layout(location = 0) out vec3 worldPosition;
void main() {
  vec2 xz = worldFromTerrainUv(uv);
  worldPosition = vec3(xz.x, terrainHeightAt(xz), xz.y);
  gl_Position = u.viewProjection * vec4(worldPosition, 1.0);
}
