// The body of wave_step.comp and wave_step_no_absorbing.comp (GLINT_WAVE_NO_ABSORBING: no edge is
// absorbing, so the SPIR-V holds none of Mur's edge writes; see kAbsXMin).
#ifndef GLINT_WAVE_STEP_GLSL
#define GLINT_WAVE_STEP_GLSL

#include "shader_interface.h"
#include "wave_common.glsl"

// One Verlet step of the wave equation (verletHeight, wave_common.glsl) in ONE dispatch for every boundary
// mode. Each invocation advances a column of kWaveStepRows cells: it loads the column's heights once, with
// one row above and one below, so up and down neighbours come from registers and a cell costs about 5.5
// image accesses instead of 7. Reads h (heightNow) and each cell's own h_prev, and writes h_new over
// h_prev: no invocation reads a texel of heightPrev that another one writes. A cell on an absorbing edge is
// written by its inward neighbour, which alone knows that neighbour's new height (Mur's rule needs it), so
// the edge cell itself is skipped and never touches heightPrev. Mirrors
// glint::reference::WaveReference::step operation by operation.

// The sponge factor and the obstacle mark come baked per cell in one image (see wave_disturb.glsl),
// so a step pays one load for both instead of a mask load and the band distance math.
layout(constant_id = kWaveSpecCellFactors) const bool kCellFactors = false;

layout(binding = 0, r32f) uniform readonly image2D heightNow;
layout(binding = 1, r32f) uniform image2D heightPrev;
layout(binding = 2, r32f) uniform readonly image2D cellFactors;
layout(binding = 3, std430) buffer Guard { uint nonFiniteCells; } guard;
layout(push_constant) uniform Block { WaveStepConstants pushed; };
WaveStepConstants pc;  // = pushed, read once at the top of main (shader_interface.h says why)

// Only the first step of a record counts non-finite heights: bad values enter h only between records
// (disturbances, uploads, outside writes), and every step's output is finite, so the later steps of a
// record would count nothing. A push-constant flag rather than a specialization constant: a second
// pipeline per variant cost more at create time than the test costs per step.
// Each invocation adds up its column's non-finite cells in a register and, when counting, makes one
// atomic add at the end: a branch to an atomic at every cell made every step 15-20% slower on lavapipe,
// even with the flag off.
uint nonFiniteHere = 0u;
void noteHeight(float h) { nonFiniteHere += waveFinite(h) ? 0u : 1u; }

// Mur's edge writes are eight sites in every row of the unrolled column: descriptions without an
// absorbing edge use the build without them (kAbsXMin, wave_common.glsl), which creates about a quarter
// faster (examples/bench/README.md).
float cellFactor(ivec2 p) { return kCellFactors ? imageLoad(cellFactors, p).r : 1.0; }

float updateCell(ivec2 p, float hc, float down, float up) {
  noteHeight(hc);
  float factor = cellFactor(p);
  if (obstacleFactor(factor)) return 0.0;
  float hp = imageLoad(heightPrev, p).r;
  float left = imageLoad(heightNow, ivec2(neighbourIndex(p.x - 1, kWidth, true, kEdgeXMin), p.y)).r;
  float right = imageLoad(heightNow, ivec2(neighbourIndex(p.x + 1, kWidth, false, kEdgeXMax), p.y)).r;
  zeroBeyondFixedEdges(p, left, right, down, up);
  float hn = verletHeight(hc, hp, left, right, down, up, pc.courantSquared, pc.dampingPerStep, kCellFactors, factor);
  return waveFinite(hn) ? hn : 0.0;
}

void writeMurCell(ivec2 edge, float hIn, float inNew, float coefficient) {
  float hEdge = imageLoad(heightNow, edge).r;
  noteHeight(hEdge);
  imageStore(heightPrev, edge, vec4(murValue(hIn, inNew, hEdge, cellFactor(edge), coefficient)));
}

// The absorbing edge cells whose inward neighbour p is: Mur's rule needs p's old and new heights.
void writeMurCells(ivec2 p, float hc, float hn) {
  if (kAbsXMin && p.x == 1) writeMurCell(ivec2(0, p.y), hc, hn, pc.murCoefficient);
  if (kAbsXMax && p.x == kWidth - 2) writeMurCell(ivec2(kWidth - 1, p.y), hc, hn, pc.murCoefficient);
  if (kAbsYMin && p.y == 1) writeMurCell(ivec2(p.x, 0), hc, hn, pc.murCoefficient);
  if (kAbsYMax && p.y == kHeight - 2) writeMurCell(ivec2(p.x, kHeight - 1), hc, hn, pc.murCoefficient);
  if (kAbsXMin && kAbsYMin && p.x == 1 && p.y == 1) writeMurCell(ivec2(0, 0), hc, hn, pc.murDiagonalCoefficient);
  if (kAbsXMax && kAbsYMin && p.x == kWidth - 2 && p.y == 1)
    writeMurCell(ivec2(kWidth - 1, 0), hc, hn, pc.murDiagonalCoefficient);
  if (kAbsXMin && kAbsYMax && p.x == 1 && p.y == kHeight - 2)
    writeMurCell(ivec2(0, kHeight - 1), hc, hn, pc.murDiagonalCoefficient);
  if (kAbsXMax && kAbsYMax && p.x == kWidth - 2 && p.y == kHeight - 2)
    writeMurCell(ivec2(kWidth - 1, kHeight - 1), hc, hn, pc.murDiagonalCoefficient);
}

void main() {
  pc = pushed;
  const int x = int(gl_GlobalInvocationID.x);
  const int y0 = int(gl_GlobalInvocationID.y) * int(kWaveStepRows);
  if (x >= kWidth || y0 >= kHeight) return;
  // column[j] is h at row y0 - 1 + j, the rows beyond an edge resolved by the edge rule (as the down
  // and up neighbours of one invocation per cell would be); rows past the grid's last are never used.
  float column[kWaveStepRows + 2];
  column[0] = imageLoad(heightNow, ivec2(x, neighbourIndex(y0 - 1, kHeight, true, kEdgeYMin))).r;
  for (int j = 1; j < int(kWaveStepRows) + 2; ++j)
    column[j] = imageLoad(heightNow, ivec2(x, neighbourIndex(y0 - 1 + j, kHeight, false, kEdgeYMax))).r;

  for (int k = 0; k < int(kWaveStepRows); ++k) {
    const ivec2 p = ivec2(x, y0 + k);
    if (p.y >= kHeight) break;
    if (isMurCell(p)) continue;  // written by its inward neighbour below
    const float hc = column[k + 1];
    const float hn = updateCell(p, hc, column[k], column[k + 2]);
    imageStore(heightPrev, p, vec4(hn));
    writeMurCells(p, hc, hn);
  }
  if ((pc.flags & kWaveBlockFlagCount) != 0u && nonFiniteHere != 0u) atomicAdd(guard.nonFiniteCells, nonFiniteHere);
}

#endif
