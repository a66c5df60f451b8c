#version 460
#extension GL_GOOGLE_include_directive : require
#include "shader_interface.h"
#include "glint/water_surface.glsl"

// For glint's tests: evaluates the engine-facing include at every texel centre, so a test can hold
// the include's positions and normals to the published texels and the stated conventions.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D surface;
layout(binding = 1, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform Block { WaveSurfaceProbeConstants pc; };

void main() {
  uvec2 cell = gl_GlobalInvocationID.xy;
  if (cell.x >= pc.width || cell.y >= pc.height) return;
  vec2 uv = (vec2(cell) + 0.5) / vec2(pc.width, pc.height);
  GlintWaterVertex v = glintWaterSurface(surface, uv, vec2(pc.worldSizeX, pc.worldSizeY), pc.heightScale);
  uint i = cell.y * pc.width + cell.x;
  results[2u * i] = vec4(v.position, v.velocity);
  results[2u * i + 1u] = vec4(v.normal, 0.0);
}
