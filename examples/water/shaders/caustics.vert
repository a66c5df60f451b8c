#version 460
#extension GL_GOOGLE_include_directive : require
#include "pond.glsl"
// Caustics by projection: each vertex of the water grid sends the sun's ray, refracted by the surface,
// down to the terrain, and is drawn where it lands in a texture over the square (seen from above). The
// fragment shader compares a triangle's area on flat water with its area where the light lands: where
// the waves focus the light the triangle shrinks and the light concentrates.
layout(location = 0) in vec2 uv;
layout(location = 0) out vec3 flatHit;
layout(location = 1) out vec3 wavyHit;
void main() {
  vec2 xz = worldFromUv(uv);
  vec4 surface = surfaceAt(uv);
  vec3 incoming = -sunDirection();
  vec3 surfacePoint = vec3(xz.x, u.water.y + surface.x, xz.y);
  wavyHit = traceTerrain(surfacePoint, refract(incoming, surface.yzw, kAirToWater));
  flatHit = traceTerrain(vec3(xz.x, u.water.y, xz.y), refract(incoming, vec3(0, 1, 0), kAirToWater));
  gl_Position = vec4(uvFromWorld(wavyHit.xz) * 2.0 - 1.0, 0.0, 1.0);
}
