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

float heightAt(int x, int y) { return clean(imageLoad(heightNow, ivec2(x, y)).r); }

void main() {
  // As in wave_step.glsl, each invocation writes a column of kWaveStepRows cells; column[j] holds the
  // height at row y0 - 1 + j as the step reads it (neighbourIndex; zeroBeyondFixedEdges then gives 0
  // beyond a fixed edge, as in the step's updateCell), so the vertical slopes reuse loads. Selects, not
  // a branch per neighbour: a branching edge rule at each of the column's 14 loads made this pipeline
  // the slowest of WaveSim's to create on lavapipe.
  const int x = int(gl_GlobalInvocationID.x);
  const int y0 = int(gl_GlobalInvocationID.y) * int(kWaveStepRows);
  if (x >= kWidth || y0 >= kHeight) return;
  float column[kWaveStepRows + 2];
  column[0] = heightAt(x, neighbourIndex(y0 - 1, kHeight, true, kEdgeYMin));
  for (int j = 1; j < int(kWaveStepRows) + 2; ++j) column[j] = heightAt(x, neighbourIndex(y0 - 1 + j, kHeight, false, kEdgeYMax));
  for (int k = 0; k < int(kWaveStepRows); ++k) {
    const ivec2 p = ivec2(x, y0 + k);
    if (p.y >= kHeight) break;
    const float hc = column[k + 1];
    float left = heightAt(neighbourIndex(p.x - 1, kWidth, true, kEdgeXMin), p.y);
    float right = heightAt(neighbourIndex(p.x + 1, kWidth, false, kEdgeXMax), p.y);
    float down = column[k], up = column[k + 2];
    zeroBeyondFixedEdges(p, left, right, down, up);
    imageStore(surface, p, surfaceTexel(hc, left, right, down, up, clean(imageLoad(heightPrev, p).r)));
  }
}
