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

// p is at most one cell outside the grid, on one axis. Moves it onto the cell whose height stands in
// for it, or returns false where the edge is fixed (the height beyond it is 0).
bool resolveNeighbour(inout ivec2 p) {
  if (p.x < 0) {
    if (kEdgeXMin == kWaveBoundaryFixed) return false;
    p.x = kEdgeXMin == kWaveBoundaryPeriodic ? kWidth - 1 : 0;
  } else if (p.x >= kWidth) {
    if (kEdgeXMax == kWaveBoundaryFixed) return false;
    p.x = kEdgeXMax == kWaveBoundaryPeriodic ? 0 : kWidth - 1;
  }
  if (p.y < 0) {
    if (kEdgeYMin == kWaveBoundaryFixed) return false;
    p.y = kEdgeYMin == kWaveBoundaryPeriodic ? kHeight - 1 : 0;
  } else if (p.y >= kHeight) {
    if (kEdgeYMax == kWaveBoundaryFixed) return false;
    p.y = kEdgeYMax == kWaveBoundaryPeriodic ? 0 : kHeight - 1;
  }
  return true;
}

#endif
