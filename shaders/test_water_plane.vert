#version 460
#extension GL_GOOGLE_include_directive : require
#include "glint/water_surface.glsl"

// For glint's tests: the seed's vertex grid, one point per cell, displaced by the published surface in
// the vertex stage, as an engine's water shader would (and so the include compiles as a vertex shader).
layout(binding = 0) uniform sampler2D surface;
layout(location = 0) out vec3 normalOut;

void main() {
  ivec2 size = textureSize(surface, 0);
  ivec2 cell = ivec2(gl_VertexIndex % size.x, gl_VertexIndex / size.x);
  vec2 uv = (vec2(cell) + 0.5) / vec2(size);
  GlintWaterVertex v = glintWaterSurface(surface, uv, vec2(1.0), 1.0);
  gl_Position = vec4(v.position.x * 2.0 - 1.0, v.position.z * 2.0 - 1.0, clamp(0.5 + v.position.y, 0.0, 1.0), 1.0);
  gl_PointSize = 1.0;
  normalOut = v.normal;
}
