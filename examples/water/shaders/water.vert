#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
// The water plane: the grid's uv reads the published surface; the height lifts the vertex.
layout(location = 0) in vec2 uv;
layout(location = 0) out vec3 worldPosition;
layout(location = 1) out vec2 surfaceUv;
void main() {
  vec2 xz = worldFromUv(uv);
  worldPosition = vec3(xz.x, u.water.y + surfaceAt(uv).x, xz.y);
  surfaceUv = uv;
  gl_Position = u.viewProjection * vec4(worldPosition, 1.0);
}
