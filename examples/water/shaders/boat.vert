#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 worldPosition;
layout(location = 1) out vec3 worldNormal;
void main() {
  vec4 world = u.boatModel * vec4(position, 1.0);
  worldPosition = world.xyz;
  worldNormal = mat3(u.boatModel) * normal;
  gl_Position = u.viewProjection * world;
}
