// Private to glint's wave passes (not installed): the grid's specialization constants, the rule for a
// neighbour beyond an edge (glint::WaveBoundary), which edges are absorbing, the finiteness test of the
// non-finite guard, the published surface's cleaning and the footprints' displacement.
// The includer may define GLINT_WAVE_NO_ABSORBING (see kAbsXMin); it must include shader_interface.h first.
//
// The functions the blocked steps inline once per column and level (the edge rule, the finiteness
// test, the Verlet update, Mur's rule, the footprints), and the blocked steps themselves, are written as
// selects between values computed beforehand: no `if` around an assignment, no early return, and no
// && or || whose right side is more than a name or a constant (kLastColumn, not kWidth - 1). glslang compiles each of those to a
// branch, spirv-opt keeps them, and lavapipe's vkCreateComputePipelines grows with the blocks it
// processes: the register strips went from 3004 blocks and 172-194 ms to 145 blocks and about 60 ms
// (examples/bench/README.md). lavapipe runs both sides of a branch anyway, and the values are the same.
#ifndef GLINT_WAVE_COMMON_GLSL
#define GLINT_WAVE_COMMON_GLSL

layout(local_size_x_id = kWaveSpecGroupX, local_size_y_id = kWaveSpecGroupY) in;
layout(constant_id = kWaveSpecWidth) const int kWidth = 2;
layout(constant_id = kWaveSpecHeight) const int kHeight = 2;
layout(constant_id = kWaveSpecEdgeXMin) const uint kEdgeXMin = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeXMax) const uint kEdgeXMax = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeYMin) const uint kEdgeYMin = kWaveBoundaryReflective;
layout(constant_id = kWaveSpecEdgeYMax) const uint kEdgeYMax = kWaveBoundaryReflective;
const int kLastColumn = kWidth - 1, kLastRow = kHeight - 1;

bool waveFinite(float value) {
  const bool nan = isnan(value), inf = isinf(value);
  return !(nan || inf);
}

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
  if (kEdgeXMax == kWaveBoundaryFixed && p.x == kLastColumn) right = 0.0;
  if (kEdgeYMin == kWaveBoundaryFixed && p.y == 0) down = 0.0;
  if (kEdgeYMax == kWaveBoundaryFixed && p.y == kLastRow) up = 0.0;
}

const bool kPeriodicX = kEdgeXMin == kWaveBoundaryPeriodic;  // checkEdges: both edges or neither
const bool kPeriodicY = kEdgeYMin == kWaveBoundaryPeriodic;

// The grid row or column that index i stands for along a periodic axis of `size` cells, for i no
// further than `reach` cells outside (a blocked step's loaded cells): adding 8 * reach * size makes the
// remainder's operand positive, since the grid is at least 2 cells wide.
int wrapIndex(int i, int size, int reach) { return (i + 8 * reach * size) % size; }

// One cell's Verlet step: h_new = h + d * sigma * ((h - h_prev) + k * laplacian), from the cell's height
// hc, its h_prev hp and its four neighbours as the edge rule gives them, with the cell's sponge sigma
// `factor` (1 outside a band) when useFactor. One order of operations for every step kernel, the CPU
// reference's, and `precise` (no multiply fused into an add, which SPIR-V otherwise allows a driver
// or spirv-opt to do differently in each kernel): that is what keeps the blocked steps bit-equal to the
// one-step pass on any device. Obstacles and the non-finite guard are the caller's (each kernel has its
// own cheapest form of them).
float verletHeight(float hc, float hp, float left, float right, float down, float up, float courantSquared,
                   float dampingPerStep, bool useFactor, float factor) {
  precise float sum = ((left + right) + down) + up;
  precise float laplacian = sum - 4.0 * hc;
  precise float v = (hc - hp) + courantSquared * laplacian;
  v *= dampingPerStep;
  precise float factored = v * factor;
  v = useFactor ? factored : v;
  precise float hn = hc + v;
  return hn;
}

// The blocked steps' form of the rule, for cell (gx, gy) whose neighbours come from a tile or strip of
// loaded cells: beyond a non-periodic edge the neighbour is the cell itself, or 0 beyond a fixed edge,
// as the one-step pass's clamped loads and zeroBeyondFixedEdges give it. (Along a periodic axis the
// loaded cells hold the wrapped ones, so nothing changes.)
void edgeRule(int gx, int gy, float hc, inout float left, inout float right, inout float down, inout float up) {
  const float beyondXMin = kEdgeXMin == kWaveBoundaryFixed ? 0.0 : hc;
  const float beyondXMax = kEdgeXMax == kWaveBoundaryFixed ? 0.0 : hc;
  const float beyondYMin = kEdgeYMin == kWaveBoundaryFixed ? 0.0 : hc;
  const float beyondYMax = kEdgeYMax == kWaveBoundaryFixed ? 0.0 : hc;
  const bool atXMin = !kPeriodicX && gx == 0, atXMax = !kPeriodicX && gx == kLastColumn;
  const bool atYMin = !kPeriodicY && gy == 0, atYMax = !kPeriodicY && gy == kLastRow;
  left = atXMin ? beyondXMin : left;
  right = atXMax ? beyondXMax : right;
  down = atYMin ? beyondYMin : down;
  up = atYMax ? beyondYMax : up;
}

// A height as the published surface takes it: non-finite values read as 0.
float clean(float value) { return waveFinite(value) ? value : 0.0; }

// The published surface's texel (glint/wave_sim.h) from a cell's cleaned height hc, its cleaned
// neighbours as the edge rule gives them and its cleaned h_prev: (h, dh/dx, dh/dy, h - h_prev), the
// slopes by central differences in height units per cell. The publish pass and both blocked steps.
vec4 surfaceTexel(float hc, float left, float right, float down, float up, float hPrev) {
  return vec4(hc, (right - left) * 0.5, (up - down) * 0.5, hc - hPrev);
}

// Which edges are absorbing (Mur's rule). The step passes come in builds without Mur's edge code
// (GLINT_WAVE_NO_ABSORBING, for descriptions without an absorbing edge): code behind a false
// specialization constant is not free on lavapipe at pipeline creation (README, Performance).
#ifdef GLINT_WAVE_NO_ABSORBING
const bool kAbsXMin = false, kAbsXMax = false, kAbsYMin = false, kAbsYMax = false;
#else
const bool kAbsXMin = kEdgeXMin == kWaveBoundaryAbsorbing;
const bool kAbsXMax = kEdgeXMax == kWaveBoundaryAbsorbing;
const bool kAbsYMin = kEdgeYMin == kWaveBoundaryAbsorbing;
const bool kAbsYMax = kEdgeYMax == kWaveBoundaryAbsorbing;
#endif

// Whether a cell factor marks an obstacle: kWaveObstacleFactor in the factor image, or -0.0, the mark the
// register strips carry (wave_step_blocked.glsl). The sign bit, so that -0.0 counts and a sponge factor of
// +0.0 (the outermost cell at spongeStrength 1) does not.
bool obstacleFactor(float factor) { return floatBitsToInt(factor) < 0; }

// Mur's new height for an absorbing edge cell (old height hEdge, cell factor edgeFactor) from its inward
// neighbour's old (hIn) and new (inNew) heights: 0 for an obstacle or a non-finite result.
float murValue(float hIn, float inNew, float hEdge, float edgeFactor, float coefficient) {
  precise float value = hIn + coefficient * (inNew - hEdge);
  const bool water = !obstacleFactor(edgeFactor), finite = waveFinite(value);
  return water && finite ? value : 0.0;
}

// Whether grid cell p lies on an absorbing edge: such a cell is written by its inward neighbour.
bool isMurCell(ivec2 p) {
  const bool xMin = kAbsXMin && p.x == 0, xMax = kAbsXMax && p.x == kLastColumn;
  const bool yMin = kAbsYMin && p.y == 0, yMax = kAbsYMax && p.y == kLastRow;
  return xMin || xMax || yMin || yMax;
}

// A queued footprint's displacement (a drop, or a body's old or new pose) at a cell centre, as
// glint::reference::WaveFootprint gives it: the disturbance pass and the blocked step land them alike.
float footprintValue(WaveFootprintData f, vec2 centre) {
  precise float dx = centre.x - f.x;
  precise float dy = centre.y - f.y;
  const float offsetX = abs(dx), offsetY = abs(dy);
  const bool inBox = !(offsetX > f.reach || offsetY > f.reach);
  precise float u = (f.cosHeading * dx + f.sinHeading * dy) * f.inverseRadiusX;
  precise float w = (f.cosHeading * dy - f.sinHeading * dx) * f.inverseRadiusY;
  precise float q = u * u + w * w;
  precise float t = 1.0 - q;
  precise float value = f.scale * (t * t);
  return inBox && q < 1.0 ? value : 0.0;
}

#endif
