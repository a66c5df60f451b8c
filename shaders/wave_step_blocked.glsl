// The body of wave_step_blocked*.comp. GLINT_WAVE_NO_ABSORBING: no edge is absorbing, so the SPIR-V holds
// none of Mur's edge code (see kAbsXMin). GLINT_WAVE_BLOCK_LEVELS: the most steps a dispatch of this
// build advances, 2, 4 (the default) or kWaveMaxSubsteps = 8. The halo is one cell more than that, so a
// build with fewer levels has less code to create and fewer cells to load a row; lavapipe creates the
// eight-level build in about 2.5 times the time of the four-level one, and it runs faster per step,
// since its loads and stores are paid once per 8 steps (examples/bench/README.md).
#ifndef GLINT_WAVE_STEP_BLOCKED_GLSL
#define GLINT_WAVE_STEP_BLOCKED_GLSL

#include "shader_interface.h"
#include "wave_common.glsl"

// Several Verlet steps in one dispatch (temporal blocking), in registers. Each invocation owns a strip of
// kStrip x kRows cells. It walks down its rows with the strip's columns widened by a halo of kHalo cells
// on each side (kLoaded columns): each iteration loads one row of h, h_prev and the cell factors, and
// every substep level s then advances the row s rows above the newest, from a window of three rows of
// level s - 1. So a cell is loaded once per dispatch (plus the halo's share), not once per step, and no
// value goes through shared memory: on lavapipe a per-lane shared-memory access cost more than the image
// load it saved (README, Performance), while these windows stay in registers or the invocation's stack.
// The final h and h_prev go to the OTHER pair of height images: the input pair is read by the
// neighbouring strips' halos, so nothing may overwrite it in this dispatch.
//
// Every array index is a compile-time constant once the [[unroll]] loops are unrolled (spirv-opt does
// it: their bounds are constants), so the windows need no indexed memory. The unrolling has a cost:
// spirv-opt 2023.1 (Debian 12) drops the NoContraction decorations that wave_common.glsl's `precise`
// puts on the arithmetic from every unrolled copy but the first, and its folding then fuses some
// multiplies into adds (GLSL.std.450 Fma). lavapipe evaluates those as a multiply and an add, so the
// results stay bit-equal there (the tests); a GPU driver would fuse them, which is one more reason the
// tiles are the GPU kernel. (SPIRV-Tools fixed the unroller in 2025.) A loop bound that depended on
// an outer loop's variable stopped the unrolling, and the step ran at a third of the bare stencil's speed.
//
// Level s of column c is exact when c is at least s from the loaded border (an absorbing edge cell too:
// its inward neighbour is then exact as well), so a halo of kMax + 1 leaves the strip exact after kMax
// steps with one more column for the slopes the surface publishes. Every cell
// is computed by the operations of wave_step.glsl in the same order, so the results are the one-step
// path's bit for bit (tests/test_wave_blocking.cpp): beyond a reflective, sponge, absorbing or fixed edge
// the edge rule supplies the neighbour (cells beyond it are computed from clamped loads and never read),
// and along a periodic axis the halo holds the wrapped cells, which evolve exactly as the cells they
// copy. An absorbing edge cell takes Mur's value from its inward neighbour's old and new heights once
// that neighbour's level is computed: an x edge from the same row, the last row from the row before it
// (already computed), the first row from the second (computed one iteration later, before any level
// reads the first row's value).
//
// Optional, by pc.flags: count non-finite heights of the strip as it loads (the first dispatch of a
// record), read the cell factors (sponge, obstacles), and in the two-level builds (kFrame) land the
// queued footprints (drops, bodies) as it loads (as wave_disturb.glsl adds them) and publish the
// surface (as wave_publish.comp). The deeper builds leave those two to their passes: their code, though
// skipped at run time, made every dispatch take about 1.5 times as long (examples/bench/README.md).

layout(binding = 0, r32f) uniform readonly image2D heightNow;
layout(binding = 1, r32f) uniform readonly image2D heightPrev;
layout(binding = 2, r32f) uniform readonly image2D cellFactors;
layout(binding = 3, std430) buffer Guard { uint nonFiniteCells; } guard;
layout(binding = 4, r32f) uniform writeonly image2D outNow;
layout(binding = 5, r32f) uniform writeonly image2D outPrev;
layout(binding = 6, rgba16f) uniform writeonly image2D surface;
layout(binding = 7, std430) readonly buffer Footprints { WaveFootprintData footprints[]; };
layout(push_constant) uniform Block { WaveStepConstants pushed; };
WaveStepConstants pc;  // = pushed, read once at the top of main (shader_interface.h says why)

const int kStrip = int(kWaveBlockStrip);
// Rows a strip walks: WaveSimDesc::stripRows as resolved. Taller strips walk their 2 * kHalo extra rows
// (the halo above and below) over more rows of their own, and leave fewer workgroups.
layout(constant_id = kWaveSpecBlockRows) const int kRows = int(kWaveBlockRows);
#ifndef GLINT_WAVE_BLOCK_LEVELS
#define GLINT_WAVE_BLOCK_LEVELS 4
#endif
const int kMax = GLINT_WAVE_BLOCK_LEVELS;
// The levels this pipeline computes: WaveSimDesc::substepsPerDispatch. Every row computes them all
// whatever pc.substeps is (branching on it would not save the work on lavapipe, see levelHeight), so a
// dispatch costs the same for any step count up to this; lavapipe folds the levels above it away.
layout(constant_id = kWaveSpecBlockLevels) const int kLevels = kMax;
const int kHalo = kMax + 1;
const int kLoaded = kStrip + 2 * kHalo;
// Whether this build lands the footprints and publishes the surface (kWaveStripsFrameLevels). A constant:
// spirv-opt removes the code of a build that does not, which is what makes that build faster (any loop
// in the row loop costs every row, even one that no invocation enters).
const bool kFrame = kMax <= int(kWaveStripsFrameLevels);

// heights[s][k][c]: level s (0: h as loaded, s: after s substeps) of column c, at rows (newest - 2,
// newest - 1, newest) for k = 0, 1, 2, where level s's newest row is s rows above the newest loaded one.
float heights[kMax + 1][3][kLoaded];
float loadedPrev[2][kLoaded];      // h_prev as loaded: rows r - 1, r (r: the newest loaded row)
float factors[kMax + 2][kLoaded];  // factors[d]: the cell factors of row r - d

// The grid row or column that loaded index i (possibly beyond an edge) reads: wrapped along a periodic
// axis, clamped otherwise (such cells are computed but never read by a cell inside the grid).
int sourceIndex(int i, int size, bool periodic) {
  const int wrapped = wrapIndex(i, size, kLoaded), clamped = clamp(i, 0, size - 1);
  return periodic ? wrapped : clamped;
}

// Mur's value for column c of an absorbing edge row at level s, from the inward row: its old heights
// heights[s - 1][inSlot] and new heights heights[s][2], the edge row's old heights heights[s - 1][edgeSlot]
// and the edge cell's factor. A corner between two absorbing edges takes its diagonal neighbour. The
// tests on c keep the reads inside the level's exact columns (see the x edges in advanceLevel).
float murRowCell(const int s, const int c, const int gx0, const int inSlot, const int edgeSlot, float edgeFactor) {
  const int gx = gx0 + c;
  float hIn = heights[s - 1][inSlot][c], inNew = heights[s][2][c], coefficient = pc.murCoefficient;
  // The tests on c are constants once unrolled; the corner tests are selects.
  if (c + 1 < kLoaded - s) {
    const float cornerIn = heights[s - 1][inSlot][c + 1], cornerNew = heights[s][2][c + 1];
    const bool corner = kAbsXMin && gx == 0;
    hIn = corner ? cornerIn : hIn;
    inNew = corner ? cornerNew : inNew;
    coefficient = corner ? pc.murDiagonalCoefficient : coefficient;
  }
  if (c > s) {
    const float cornerIn = heights[s - 1][inSlot][c - 1], cornerNew = heights[s][2][c - 1];
    const bool corner = kAbsXMax && gx == kLastColumn;
    hIn = corner ? cornerIn : hIn;
    inNew = corner ? cornerNew : inNew;
    coefficient = corner ? pc.murDiagonalCoefficient : coefficient;
  }
  return murValue(hIn, inNew, heights[s - 1][edgeSlot][c], edgeFactor, coefficient);
}

// Level n's height in window slot `slot` of column c, n = 0..kMax: selects, since lavapipe runs every
// case of a branch (masked). The levels above kLevels stay 0 and are never named.
float levelHeight(int n, const int slot, const int c) {
  float value = heights[0][slot][c];
  [[unroll]] for (int s = 1; s <= kMax; ++s) value = n == s ? heights[s][slot][c] : value;
  return value;
}

// Level s's row r - s (see main).
void advanceLevel(const int s, const int r, const int gx0) {
  const int gy = r - s;  // the row level s computes
  float next[kLoaded];
  // Columns nearer the loaded border than s are not exact at this level and never read.
  [[unroll]] for (int c = s; c < kLoaded - s; ++c) {
    const int gx = gx0 + c;
    const float hc = heights[s - 1][1][c];
    const float hpc = s == 1 ? loadedPrev[0][c] : heights[max(s - 2, 0)][0][c];
    float left = heights[s - 1][1][c - 1];
    float right = heights[s - 1][1][c + 1];
    float down = heights[s - 1][0][c];
    float up = heights[s - 1][2][c];
    edgeRule(gx, gy, hc, left, right, down, up);
    // Always multiplied by the factor: it is 1.0 when the factors are unused, and -0.0 in an obstacle,
    // whose height (0 from the load on) that keeps at +0, as the one-step pass's 0 (main says why).
    const float hn = verletHeight(hc, hpc, left, right, down, up, pc.courantSquared, pc.dampingPerStep, true, factors[s][c]);
    next[c] = waveFinite(hn) ? hn : 0.0;  // the guard; a select, not a branch (lavapipe masks every write under one)
  }
  // Absorbing x edges, from the inward neighbour in this row. Over the level's whole exact range: an
  // edge cell in the last exact column still feeds the next levels (and at the last level the slopes).
  // The inward neighbour is exact too whenever the edge cell lies in that range (the first edge
  // lies left of every strip's own cells, the last one right of them), so the tests on c only keep
  // the reads inside the level's columns.
  if (kAbsXMin || kAbsXMax) {
    [[unroll]] for (int c = s; c < kLoaded - s; ++c) {
      const int gx = gx0 + c;
      if (c + 1 < kLoaded - s) {  // a constant once unrolled, as c > s below
        const float mur = murValue(heights[s - 1][1][c + 1], next[c + 1], heights[s - 1][1][c], factors[s][c], pc.murCoefficient);
        next[c] = kAbsXMin && gx == 0 ? mur : next[c];
      }
      if (c > s) {
        const float mur = murValue(heights[s - 1][1][c - 1], next[c - 1], heights[s - 1][1][c], factors[s][c], pc.murCoefficient);
        next[c] = kAbsXMax && gx == kLastColumn ? mur : next[c];
      }
    }
  }
  // An absorbing last row, from the row before it (level s's newest row so far); its corners
  // between two absorbing edges from the diagonal neighbour.
  if (kAbsYMax) {
    const bool onLastRow = gy == kLastRow;
    [[unroll]] for (int c = s; c < kLoaded - s; ++c) {
      const float mur = murRowCell(s, c, gx0, 0, 1, factors[s][c]);
      next[c] = onLastRow ? mur : next[c];
    }
  }
  [[unroll]] for (int c = s; c < kLoaded - s; ++c) {
    heights[s][0][c] = heights[s][1][c];
    heights[s][1][c] = heights[s][2][c];
    heights[s][2][c] = next[c];
  }
  // An absorbing first row, now that the second row of this level is known (its slot 1; the second
  // row is slot 2). No level has read it yet: level s + 1 computes the first row next.
  if (kAbsYMin) {
    const bool secondRow = gy == 1;
    [[unroll]] for (int c = s; c < kLoaded - s; ++c) {
      const float mur = murRowCell(s, c, gx0, 1, 0, factors[s + 1][c]);
      heights[s][1][c] = secondRow ? mur : heights[s][1][c];
    }
  }
}

void main() {
  pc = pushed;
  const bool publish = (pc.flags & kWaveBlockFlagPublish) != 0u;
  const bool useFactors = (pc.flags & kWaveBlockFlagFactors) != 0u;
  const bool count = (pc.flags & kWaveBlockFlagCount) != 0u;
  const bool land = (pc.flags & kWaveBlockFlagFootprints) != 0u;
  const int substeps = int(pc.substeps);
  const int x0 = int(gl_GlobalInvocationID.x) * kStrip;
  const int y0 = int(gl_GlobalInvocationID.y) * kRows;
  if (x0 >= kWidth || y0 >= kHeight) return;
  const int gx0 = x0 - kHalo;  // the grid column of loaded column 0
  const int lastRow = min(y0 + kRows, kHeight) - 1;

  int sourceColumn[kLoaded];
  [[unroll]] for (int c = 0; c < kLoaded; ++c) {
    sourceColumn[c] = sourceIndex(gx0 + c, kWidth, kPeriodicX);
    [[unroll]] for (int s = 0; s <= kMax; ++s) heights[s][0][c] = heights[s][1][c] = heights[s][2][c] = 0.0;
    loadedPrev[0][c] = loadedPrev[1][c] = 0.0;
    [[unroll]] for (int d = 0; d <= kMax + 1; ++d) factors[d][c] = 0.0;
  }

  uint nonFinite = 0u;
  // Row r of the first iteration is the first that the strip's first row needs after `substeps` steps
  // (one more for the slopes); the loop ends once the strip's last row is stored.
  [[dont_unroll]] for (int r = y0 - substeps - 1; r <= lastRow + substeps + 1; ++r) {
    const int sourceRow = sourceIndex(r, kHeight, kPeriodicY);
    float h[kLoaded], hp[kLoaded], factor[kLoaded];
    [[unroll]] for (int c = 0; c < kLoaded; ++c) {
      const ivec2 q = ivec2(sourceColumn[c], sourceRow);
      h[c] = imageLoad(heightNow, q).r;
      hp[c] = imageLoad(heightPrev, q).r;
      const float loadedFactor = imageLoad(cellFactors, q).r;  // bound whether or not it is used
      // An obstacle loads as height 0 with the factor -0.0: each level's update then gives hc + v * -0.0,
      // +0 again (or a non-finite value, which the guard makes 0), so no level needs an obstacle select
      // of its own.
      const bool marked = obstacleFactor(loadedFactor), obstacle = useFactors && marked;
      factor[c] = useFactors ? (obstacle ? -0.0 : loadedFactor) : 1.0;
      h[c] = obstacle ? 0.0 : h[c];
      hp[c] = obstacle ? 0.0 : hp[c];
    }
    if (kFrame && land) {
      float delta[kLoaded];
      [[unroll]] for (int c = 0; c < kLoaded; ++c) delta[c] = 0.0;
      [[dont_unroll]] for (uint f = 0u; f < pc.footprintCount; ++f) {
        const WaveFootprintData footprint = footprints[pc.firstFootprint + f];
        [[unroll]] for (int c = 0; c < kLoaded; ++c)
          delta[c] += footprintValue(footprint, vec2(sourceColumn[c], sourceRow) + 0.5);
      }
      [[unroll]] for (int c = 0; c < kLoaded; ++c) {
        const bool water = !obstacleFactor(factor[c]), moved = delta[c] != 0.0;
        const float hMoved = h[c] + delta[c], hpMoved = hp[c] + delta[c];
        h[c] = water && moved ? hMoved : h[c];
        hp[c] = water && moved ? hpMoved : hp[c];
      }
    }
    [[unroll]] for (int c = 0; c < kLoaded; ++c) {
      // Each grid cell once: the strip's own cells, not the halo's copies.
      const bool own = c >= kHalo && c < kHalo + kStrip, inGrid = gx0 + c < kWidth, inRows = r >= y0 && r <= lastRow;
      const bool bad = !waveFinite(h[c]);
      nonFinite += count && own && inGrid && inRows && bad ? 1u : 0u;
      heights[0][0][c] = heights[0][1][c];
      heights[0][1][c] = heights[0][2][c];
      heights[0][2][c] = h[c];
      loadedPrev[0][c] = loadedPrev[1][c];
      loadedPrev[1][c] = hp[c];
      [[unroll]] for (int d = kMax + 1; d > 0; --d) factors[d][c] = factors[d - 1][c];
      factors[0][c] = factor[c];
    }

    // One call a level, not a loop over s: advanceLevel's loops are bounded by s, and spirv-opt does not
    // unroll a loop whose bound depends on an outer loop's variable. The #if keeps a build's array
    // indices within its levels; kLevels drops the levels above the pipeline's limit.
    advanceLevel(1, r, gx0);
    if (kLevels >= 2) advanceLevel(2, r, gx0);
#if GLINT_WAVE_BLOCK_LEVELS >= 4
    if (kLevels >= 3) advanceLevel(3, r, gx0);
    if (kLevels >= 4) advanceLevel(4, r, gx0);
#endif
#if GLINT_WAVE_BLOCK_LEVELS >= 8
    if (kLevels >= 5) advanceLevel(5, r, gx0);
    if (kLevels >= 6) advanceLevel(6, r, gx0);
    if (kLevels >= 7) advanceLevel(7, r, gx0);
    if (kLevels >= 8) advanceLevel(8, r, gx0);
#endif

    // Level `substeps`'s middle row is finished (the slopes need the row after it). Every level is
    // computed whatever `substeps` is (a branch would not save the work on lavapipe, see levelHeight); the
    // stores take the level that `substeps` names.
    const int ro = r - substeps - 1;
    if (ro >= y0 && ro <= lastRow) {
      // Row ro at that level, with a column beyond the strip on each side for the slopes, and h_prev.
      float done[kLoaded], donePrev[kLoaded];
      [[unroll]] for (int c = kHalo - 1; c <= kHalo + kStrip; ++c) done[c] = levelHeight(substeps, 1, c);
      [[unroll]] for (int c = kHalo; c < kHalo + kStrip; ++c) donePrev[c] = levelHeight(substeps - 1, 0, c);
      [[unroll]] for (int c = kHalo; c < kHalo + kStrip; ++c) {
        const int gx = gx0 + c;
        if (gx < kWidth) {
          imageStore(outNow, ivec2(gx, ro), vec4(done[c]));
          imageStore(outPrev, ivec2(gx, ro), vec4(donePrev[c]));
        }
      }
      // A loop that runs once or never rather than an if: lavapipe skips a loop that no invocation
      // enters, while it runs an if's body masked (the surface stores would cost as much as real ones).
      if (kFrame) [[dont_unroll]] for (uint once = publish ? 0u : 1u; once < 1u; ++once) {
        [[unroll]] for (int c = kHalo; c < kHalo + kStrip; ++c) {
          const int gx = gx0 + c;
          if (gx < kWidth) {
            // As wave_publish.comp: neighbours beyond an edge as the step sees them.
            const float hc = clean(done[c]);
            float left = clean(done[c - 1]);
            float right = clean(done[c + 1]);
            float down = clean(levelHeight(substeps, 0, c));
            float up = clean(levelHeight(substeps, 2, c));
            edgeRule(gx, ro, hc, left, right, down, up);
            imageStore(surface, ivec2(gx, ro), surfaceTexel(hc, left, right, down, up, clean(donePrev[c])));
          }
        }
      }
    }
  }
  if (count && nonFinite != 0u) atomicAdd(guard.nonFiniteCells, nonFinite);
}

#endif
