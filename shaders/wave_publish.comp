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
  // As in wave_step.glsl, each invocation writes a column of kWaveStepRows cells; column[j] holds the
  // height at row y0 - 1 + j as heightNeighbour would read it, so the vertical slopes reuse loads.
  const int x = int(gl_GlobalInvocationID.x);
  const int y0 = int(gl_GlobalInvocationID.y) * int(kWaveStepRows);
  if (x >= kWidth || y0 >= kHeight) return;
  float column[kWaveStepRows + 2];
  for (int j = 0; j < int(kWaveStepRows) + 2; ++j) column[j] = heightNeighbour(ivec2(x, y0 - 1 + j));
  for (int k = 0; k < int(kWaveStepRows); ++k) {
    const ivec2 p = ivec2(x, y0 + k);
    if (p.y >= kHeight) break;
    const float hc = column[k + 1];
    const float slopeX = (heightNeighbour(p + ivec2(1, 0)) - heightNeighbour(p + ivec2(-1, 0))) * 0.5;
    const float slopeY = (column[k + 2] - column[k]) * 0.5;
    const float velocity = hc - clean(imageLoad(heightPrev, p).r);
    imageStore(surface, p, vec4(hc, slopeX, slopeY, velocity));
  }
}
