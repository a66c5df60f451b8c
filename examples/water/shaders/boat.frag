#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
layout(location = 0) in vec3 worldPosition;
layout(location = 1) in vec3 worldNormal;
layout(location = 0) out vec4 color;
void main() {
  vec3 n = normalize(worldNormal);
  if (dot(n, u.cameraPosition.xyz - worldPosition) < 0.0) n = -n;
  vec3 paint = worldPosition.y > u.water.y + 0.03 ? vec3(0.85, 0.82, 0.75) : vec3(0.62, 0.16, 0.10);
  vec3 sun = vec3(1.0, 0.95, 0.85) * u.sunDirection.w;
  vec3 lit = paint * (vec3(0.30, 0.36, 0.45) + sun * max(dot(n, sunDirection()), 0.0));
  color = vec4(toneMap(lit), 1.0);
}
