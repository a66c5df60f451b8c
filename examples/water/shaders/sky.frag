#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
layout(location = 0) in vec2 ndc;
layout(location = 0) out vec4 color;
void main() {
  mat4 toWorld = inverse(u.viewProjection);
  vec4 near = toWorld * vec4(ndc, 0.0, 1.0);
  vec4 far = toWorld * vec4(ndc, 1.0, 1.0);
  vec3 direction = normalize(far.xyz / far.w - near.xyz / near.w);
  color = vec4(toneMap(sky(direction)), 1.0);
}
