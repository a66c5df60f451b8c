#version 460
#extension GL_GOOGLE_include_directive : require
#include "shader_interface.h"
#include "wave_common.glsl"

// Writes the published surface (glint/wave_sim.h): per cell (h, dh/dx, dh/dy, h - h_prev), slopes by
// central differences in height units per cell, neighbours beyond an edge as the step sees them.
// Non-finite heights (possible only in a frame with no step after a bad disturbance) publish as 0, so
// an engine's vertex shader never meets one. Mirrors glint::reference::WaveReference::published.

layout(binding = 0, r32f) uniform readonly image2D heightNow;
layout(binding = 1, r32f) uniform readonly image2D heightPrev;
layout(binding = 2, rgba16f) uniform writeonly image2D surface;

float clean(float value) { return waveFinite(value) ? value : 0.0; }

float heightNeighbour(ivec2 p) {
  if (!resolveNeighbour(p)) return 0.0;
  return clean(imageLoad(heightNow, p).r);
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (!insideGrid(p)) return;
  float hc = clean(imageLoad(heightNow, p).r);
  float slopeX = (heightNeighbour(p + ivec2(1, 0)) - heightNeighbour(p + ivec2(-1, 0))) * 0.5;
  float slopeY = (heightNeighbour(p + ivec2(0, 1)) - heightNeighbour(p + ivec2(0, -1))) * 0.5;
  float velocity = hc - clean(imageLoad(heightPrev, p).r);
  imageStore(surface, p, vec4(hc, slopeX, slopeY, velocity));
}
