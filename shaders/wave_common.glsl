// Private to glint's wave passes (not installed): the grid's specialization constants, the rule for a
// neighbour beyond an edge (glint::WaveBoundary) and the finiteness test of the non-finite guard.
// The includer defines nothing; it must include shader_interface.h first.
#ifndef GLINT_WAVE_COMMON_GLSL
#define GLINT_WAVE_COMMON_GLSL

layout(local_size_x_id = kWaveSpecGroupX, local_size_y_id = kWaveSpecGroupY) in;
layout(constant_id = kWaveSpecWidth) const int kWidth = 2;
layout(constant_id = kWaveSpecHeight) const int kHeight = 2;
layout(constant_id = kWaveSpecEdgeXMin) const uint kEdgeXMin = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeXMax) const uint kEdgeXMax = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeYMin) const uint kEdgeYMin = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeYMax) const uint kEdgeYMax = kWaveBoundaryReflective;

bool waveFinite(float value) { return !(isnan(value) || isinf(value)); }

bool insideGrid(ivec2 p) { return p.x >= 0 && p.y >= 0 && p.x < kWidth && p.y < kHeight; }

// The index of a neighbour one cell beyond an edge (i = -1 below, i = size above), by the edge's rule,
// as selects on specialization constants rather than branches, so every invocation runs the same few
// instructions: an edge clamps (reflective, absorbing, sponge, and the ghost of fixed, which the caller
// then reads as 0) or wraps (periodic). Indices inside the grid come back unchanged.
int neighbourIndex(int i, int size, bool below, uint mode) {
  if (below) return mode == kWaveBoundaryPeriodic ? (i < 0 ? size - 1 : i) : max(i, 0);
  return mode == kWaveBoundaryPeriodic ? (i >= size ? 0 : i) : min(i, size - 1);
}

// The other half of the rule: beyond a fixed edge the height is 0, so the neighbours of cell p that
// neighbourIndex clamped onto a fixed edge's ghost (left, right, down, up) read 0.
void zeroBeyondFixedEdges(ivec2 p, inout float left, inout float right, inout float down, inout float up) {
  if (kEdgeXMin == kWaveBoundaryFixed && p.x == 0) left = 0.0;
  if (kEdgeXMax == kWaveBoundaryFixed && p.x == kWidth - 1) right = 0.0;
  if (kEdgeYMin == kWaveBoundaryFixed && p.y == 0) down = 0.0;
  if (kEdgeYMax == kWaveBoundaryFixed && p.y == kHeight - 1) up = 0.0;
}

#endif
