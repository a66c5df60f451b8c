#version 460
#extension GL_GOOGLE_include_directive : require
#include "shader_interface.h"
#include "wave_common.glsl"

// Several Verlet steps in one dispatch (temporal blocking), in shared memory: the blocked step's
// kernel for GPUs (WaveBlockedKernel::sharedTiles; wave_step_blocked.glsl is the one for CPU devices).
// Each workgroup loads its kWaveBlockTile-square tile of h, h_prev and the cell factors plus a halo
// around it into shared memory, advances pc.substeps steps there and writes the tile's final h and
// h_prev to the OTHER pair of height images (the input pair is read by the neighbouring workgroups'
// halos, so nothing may overwrite it in this dispatch).
//
// Each substep recomputes a ring one cell narrower than the one before, so after s substeps the cells
// at least s from the loaded border hold exact values: a halo of `substeps` cells leaves the tile exact,
// one more cell leaves its neighbours exact too, which publishing (the slopes) needs, and so does an
// absorbing last column or row that starts a tile (its Mur value needs the neighbour before it). Every cell is
// computed by the operations of wave_step.glsl in the same order, so the results are the one-step
// path's bit for bit (tests/test_wave_blocking.cpp): beyond a reflective, sponge, absorbing or fixed edge
// no cell is loaded and edgeRule supplies the neighbour; along a periodic axis the halo holds the
// wrapped cells, which evolve exactly as the cells they copy. An absorbing edge cell is written by its
// inward neighbour (Mur), as in wave_step.glsl.
//
// Optional, by pc.flags: count non-finite heights of the tile as it loads (the first dispatch of a
// record), land the queued footprints (drops, bodies) as it loads (as wave_disturb.glsl adds them),
// read the cell factors (sponge, obstacles), and publish the surface (as wave_publish.comp).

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

const int kTile = int(kWaveBlockTile);
const int kSide = int(kWaveBlockTileSide);
// [plane][cell]: of planes 0 and 1, plane (s - 1) & 1 holds h during substep s and the other one h_prev,
// which the substep overwrites with h_new cell by cell (each cell reads only its own h_prev); plane
// kFactorPlane holds the cell factors. shader_interface.h sizes it for the library's shared-memory check.
const int kFactorPlane = 2;
shared float planes[kWaveBlockTilePlanes][kSide * kSide];

// Whether loaded cell g (grid coordinates, possibly beyond an edge) stands for a grid cell: false
// beyond a non-periodic edge (such cells are neither loaded nor computed, and never read).
bool present(ivec2 g) {
  return (kPeriodicX || (g.x >= 0 && g.x < kWidth)) && (kPeriodicY || (g.y >= 0 && g.y < kHeight));
}

// The grid cell a present loaded cell g (at most kSide cells outside) stands for: wrapped along a
// periodic axis.
ivec2 sourceCell(ivec2 g) {
  return ivec2(kPeriodicX ? wrapIndex(g.x, kWidth, kSide) : g.x, kPeriodicY ? wrapIndex(g.y, kHeight, kSide) : g.y);
}

// The absorbing edge cell at loaded index `edge`, from its inward neighbour (as wave_step.glsl's
// writeMurCell).
void writeMurCell(int now, int next, int edge, float hIn, float inNew, float coefficient) {
  planes[next][edge] = murValue(hIn, inNew, planes[now][edge], planes[kFactorPlane][edge], coefficient);
}

void main() {
  pc = pushed;
  const bool publish = (pc.flags & kWaveBlockFlagPublish) != 0u;
  const bool useFactors = (pc.flags & kWaveBlockFlagFactors) != 0u;
  const bool count = (pc.flags & kWaveBlockFlagCount) != 0u;
  const bool land = (pc.flags & kWaveBlockFlagFootprints) != 0u;
  const int substeps = int(pc.substeps);
  // One more cell for the slopes when publishing, and whenever the last column or row is absorbing: when
  // such an edge cell is a tile's first column or row, Mur's rule needs its inward neighbour, in the
  // halo, at the final level too.
  const int halo = substeps + (publish || kAbsXMax || kAbsYMax ? 1 : 0);
  const int side = kTile + 2 * halo;
  const ivec2 tileOrigin = ivec2(gl_WorkGroupID.xy) * kTile;
  const ivec2 base = tileOrigin - halo;  // grid coordinates of loaded cell (0, 0)
  const ivec2 lid = ivec2(gl_LocalInvocationID.xy);
  const ivec2 groupSize = ivec2(gl_WorkGroupSize.xy);

  for (int ly = lid.y; ly < side; ly += groupSize.y) {
    for (int lx = lid.x; lx < side; lx += groupSize.x) {
      const ivec2 g = base + ivec2(lx, ly);
      if (!present(g)) continue;
      const ivec2 source = sourceCell(g);
      const int i = ly * side + lx;
      float h = imageLoad(heightNow, source).r;
      float hp = imageLoad(heightPrev, source).r;
      const float factor = useFactors ? imageLoad(cellFactors, source).r : 1.0;
      if (land && !obstacleFactor(factor)) {
        const vec2 centre = vec2(source) + 0.5;
        float delta = 0.0;
        for (uint f = 0u; f < pc.footprintCount; ++f) delta += footprintValue(footprints[pc.firstFootprint + f], centre);
        if (delta != 0.0) {
          h += delta;
          hp += delta;
        }
      }
      // Each grid cell once: the tile's own cells, not the halo's copies.
      if (count && !waveFinite(h) && lx >= halo && ly >= halo && lx < halo + kTile && ly < halo + kTile &&
          insideGrid(g))
        atomicAdd(guard.nonFiniteCells, 1u);
      planes[0][i] = h;
      planes[1][i] = hp;
      planes[kFactorPlane][i] = factor;
    }
  }
  barrier();

  for (int s = 1; s <= substeps; ++s) {
    const int now = (s - 1) & 1;
    const int next = now ^ 1;
    for (int ly = s + lid.y; ly < side - s; ly += groupSize.y) {
      for (int lx = s + lid.x; lx < side - s; lx += groupSize.x) {
        const ivec2 g = base + ivec2(lx, ly);
        if (!present(g)) continue;
        if (isMurCell(g)) continue;  // written by its inward neighbour below
        const int i = ly * side + lx;
        const float hc = planes[now][i];
        const float factor = planes[kFactorPlane][i];
        float hn = 0.0;
        if (!obstacleFactor(factor)) {  // not an obstacle
          const float hp = planes[next][i];
          float left = planes[now][i - 1];
          float right = planes[now][i + 1];
          float down = planes[now][i - side];
          float up = planes[now][i + side];
          edgeRule(g.x, g.y, hc, left, right, down, up);
          hn = verletHeight(hc, hp, left, right, down, up, pc.courantSquared, pc.dampingPerStep, useFactors, factor);
          if (!waveFinite(hn)) hn = 0.0;
        }
        planes[next][i] = hn;
        if (kAbsXMin && g.x == 1) writeMurCell(now, next, i - 1, hc, hn, pc.murCoefficient);
        if (kAbsXMax && g.x == kWidth - 2) writeMurCell(now, next, i + 1, hc, hn, pc.murCoefficient);
        if (kAbsYMin && g.y == 1) writeMurCell(now, next, i - side, hc, hn, pc.murCoefficient);
        if (kAbsYMax && g.y == kHeight - 2) writeMurCell(now, next, i + side, hc, hn, pc.murCoefficient);
        if (kAbsXMin && kAbsYMin && g.x == 1 && g.y == 1)
          writeMurCell(now, next, i - side - 1, hc, hn, pc.murDiagonalCoefficient);
        if (kAbsXMax && kAbsYMin && g.x == kWidth - 2 && g.y == 1)
          writeMurCell(now, next, i - side + 1, hc, hn, pc.murDiagonalCoefficient);
        if (kAbsXMin && kAbsYMax && g.x == 1 && g.y == kHeight - 2)
          writeMurCell(now, next, i + side - 1, hc, hn, pc.murDiagonalCoefficient);
        if (kAbsXMax && kAbsYMax && g.x == kWidth - 2 && g.y == kHeight - 2)
          writeMurCell(now, next, i + side + 1, hc, hn, pc.murDiagonalCoefficient);
      }
    }
    barrier();
  }

  const int last = substeps & 1;  // the plane holding the final h
  for (int ly = halo + lid.y; ly < halo + kTile; ly += groupSize.y) {
    for (int lx = halo + lid.x; lx < halo + kTile; lx += groupSize.x) {
      const ivec2 g = base + ivec2(lx, ly);
      if (!insideGrid(g)) continue;
      const int i = ly * side + lx;
      const float h = planes[last][i];
      const float hp = planes[last ^ 1][i];
      imageStore(outNow, g, vec4(h));
      imageStore(outPrev, g, vec4(hp));
      if (publish) {
        // As wave_publish.comp: neighbours beyond an edge as the step sees them.
        const float hc = clean(h);
        float left = clean(planes[last][i - 1]);
        float right = clean(planes[last][i + 1]);
        float down = clean(planes[last][i - side]);
        float up = clean(planes[last][i + side]);
        edgeRule(g.x, g.y, hc, left, right, down, up);
        imageStore(surface, g, surfaceTexel(hc, left, right, down, up, clean(hp)));
      }
    }
  }
}
