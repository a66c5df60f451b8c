#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_memory_scope_semantics : require
#include "toksvig_mips_common.glsl"

// The whole chain in one dispatch.
//
// Sums over a "virtual" pyramid: virtual texel v of level L sums the base texels [v 2^L, (v + 1) 2^L)
// clipped to the image, on a grid of ceil(size / 2^L). It reduces by plain 2 x 2 sums, so a workgroup
// can build levels 1..6 of a 64 x 64 tile on its own. A real texel of level L (floor sizing) is the same
// as its virtual texel, except the last column (row) when the virtual grid is one wider (taller): that
// texel's footprint also takes the next virtual texel, which may lie in another tile. Such texels go to
// an edge list in the scratch buffer instead of the image; so do the tiles' level-6 sums.
//
// The last workgroup to finish (an atomic counter, reset to 0 by the host before the dispatch) then
// merges the edge texels and builds levels 7 and up from the level-6 sums. Every level is the plain
// average of the base texels it covers, like the reference and the per-level path.
layout(local_size_x = kToksvigMipGroupSize, local_size_y = kToksvigMipGroupSize) in;

layout(binding = 2, rgba16f) uniform writeonly image2D normalMips[kToksvigMipMaxLevels];
layout(binding = 3, rg16f) uniform writeonly image2D factorMips[kToksvigMipMaxLevels];
layout(binding = 4, r16f) uniform writeonly image2D alphaMips[kToksvigMipMaxLevels];

// Coherent: written by every workgroup, read by the last one.
layout(binding = 5, std430) coherent buffer Scratch {
  uint finishedGroups;
  uint padding[3];
  // tiles (level-6 sums, tilesX * tilesY), then levels 7.. (virtual grids), then the edge lists of
  // levels 1..6 (for each level: two columns of its virtual height, then two rows of its virtual width)
  vec4 sums[];
} scratch;

shared vec4 sums2[16][16];
shared vec4 sums3[8][8];
shared vec4 sums4[4][4];
shared vec4 sums5[2][2];
shared bool isLastGroup;

uint virtualSize(uint size, uint level) { return (size + (1u << level) - 1u) >> level; }
uvec2 virtualSize2(uint level) { return uvec2(virtualSize(pc.width, level), virtualSize(pc.height, level)); }
uvec2 mipSize2(uint level) { return uvec2(mipSize(pc.width, level), mipSize(pc.height, level)); }

// Where levels above the tiles start in scratch.sums (level >= kToksvigMipTileLevels + 1).
uint upperOffset(uint level) {
  uint offset = pc.tilesX * pc.tilesY;
  for (uint l = kToksvigMipTileLevels + 1u; l < level; ++l) offset += virtualSize(pc.width, l) * virtualSize(pc.height, l);
  return offset;
}
// Where the edge lists of tile level `level` (1..6) start.
uint edgeOffset(uint level) {
  uint offset = upperOffset(max(pc.levelCount, kToksvigMipTileLevels + 1u));
  for (uint l = 1u; l < level; ++l) offset += 2u * (virtualSize(pc.width, l) + virtualSize(pc.height, l));
  return offset;
}
// Column k (0: the last real column, 1: the virtual one after it), virtual row y.
uint edgeColumn(uint level, uint k, uint y) { return edgeOffset(level) + 2u * y + k; }
// Row k, virtual column x.
uint edgeRow(uint level, uint x, uint k) { return edgeOffset(level) + 2u * virtualSize(pc.height, level) + k * virtualSize(pc.width, level) + x; }

#define GLINT_STORE_CASE(images, i, value) \
  case i: imageStore(images[i], q, value); break;
#define GLINT_STORE(images, value)                                                                          \
  switch (level) {                                                                                          \
    GLINT_STORE_CASE(images, 0, value) GLINT_STORE_CASE(images, 1, value) GLINT_STORE_CASE(images, 2, value)    \
    GLINT_STORE_CASE(images, 3, value) GLINT_STORE_CASE(images, 4, value) GLINT_STORE_CASE(images, 5, value)    \
    GLINT_STORE_CASE(images, 6, value) GLINT_STORE_CASE(images, 7, value) GLINT_STORE_CASE(images, 8, value)    \
    GLINT_STORE_CASE(images, 9, value) GLINT_STORE_CASE(images, 10, value) GLINT_STORE_CASE(images, 11, value)  \
    GLINT_STORE_CASE(images, 12, value) GLINT_STORE_CASE(images, 13, value) GLINT_STORE_CASE(images, 14, value) \
    GLINT_STORE_CASE(images, 15, value)                                                                     \
  }

// The images are indexed by constants only (a switch): dynamic indexing of storage image arrays is a
// device feature glint does not ask for.
void storeLevel(uint level, uvec2 p, vec4 mean) {
  ivec2 q = ivec2(p);
  GLINT_STORE(normalMips, normalTexel(mean))
  if (kWriteFactor) { GLINT_STORE(factorMips, factorTexel(mean)) }
  if (kRoughness != kToksvigRoughnessNone) { GLINT_STORE(alphaMips, alphaTexel(mean)) }
}

// A virtual texel's sum, from the tile that holds it: into the image, or to the edge lists when the
// real texel also takes a virtual texel from beyond the tile.
void emit(uint level, uvec2 v, vec4 sum) {
  uvec2 grid = virtualSize2(level);
  if (level >= pc.levelCount || v.x >= grid.x || v.y >= grid.y) return;
  uvec2 size = mipSize2(level);
  bool mergeX = grid.x > size.x && v.x + 1u >= size.x;
  bool mergeY = grid.y > size.y && v.y + 1u >= size.y;
  if (mergeX) {
    scratch.sums[edgeColumn(level, v.x - (size.x - 1u), v.y)] = sum;
  } else if (mergeY) {
    scratch.sums[edgeRow(level, v.x, v.y - (size.y - 1u))] = sum;
  } else {
    storeLevel(level, v, sum / footprintArea(level, v));
  }
}

// The last workgroup: the merged edge texels of levels 1..6, then levels 7.. from the tiles' sums.
void finishChain() {
  const uint invocations = kToksvigMipGroupSize * kToksvigMipGroupSize;
  uint self = gl_LocalInvocationIndex;
  uint tileTop = min(kToksvigMipTileLevels, pc.levelCount - 1u);
  for (uint level = 1u; level <= tileTop; ++level) {
    uvec2 grid = virtualSize2(level);
    uvec2 size = mipSize2(level);
    bool mergeX = grid.x > size.x;
    bool mergeY = grid.y > size.y;
    if (mergeX) {
      uint x = size.x - 1u;
      for (uint y = self; y < size.y; y += invocations) {
        vec4 sum = scratch.sums[edgeColumn(level, 0u, y)] + scratch.sums[edgeColumn(level, 1u, y)];
        if (mergeY && y + 1u == size.y)
          sum += scratch.sums[edgeColumn(level, 0u, y + 1u)] + scratch.sums[edgeColumn(level, 1u, y + 1u)];
        storeLevel(level, uvec2(x, y), sum / footprintArea(level, uvec2(x, y)));
      }
    }
    if (mergeY) {
      uint y = size.y - 1u;
      uint columns = mergeX ? size.x - 1u : size.x;
      for (uint x = self; x < columns; x += invocations) {
        vec4 sum = scratch.sums[edgeRow(level, x, 0u)] + scratch.sums[edgeRow(level, x, 1u)];
        storeLevel(level, uvec2(x, y), sum / footprintArea(level, uvec2(x, y)));
      }
    }
  }

  for (uint level = kToksvigMipTileLevels + 1u; level < pc.levelCount; ++level) {
    uvec2 grid = virtualSize2(level);
    uvec2 below = virtualSize2(level - 1u);
    uint from = level == kToksvigMipTileLevels + 1u ? 0u : upperOffset(level - 1u);
    uint to = upperOffset(level);
    for (uint i = self; i < grid.x * grid.y; i += invocations) {
      uvec2 v = uvec2(i % grid.x, i / grid.x);
      vec4 sum = vec4(0.0);
      for (uint dy = 0u; dy < 2u; ++dy)
        for (uint dx = 0u; dx < 2u; ++dx) {
          uvec2 c = 2u * v + uvec2(dx, dy);
          if (c.x < below.x && c.y < below.y) sum += scratch.sums[from + c.y * below.x + c.x];
        }
      scratch.sums[to + i] = sum;
    }
    memoryBarrierBuffer();
    barrier();
    uvec2 size = mipSize2(level);
    for (uint i = self; i < size.x * size.y; i += invocations) {
      uvec2 p = uvec2(i % size.x, i / size.x);
      // The virtual texels this real texel takes: itself, and the one after it on a last column or row
      // whose virtual grid is one larger.
      uvec2 last = uvec2(p.x + 1u == size.x ? grid.x - 1u : p.x, p.y + 1u == size.y ? grid.y - 1u : p.y);
      vec4 sum = vec4(0.0);
      for (uint y = p.y; y <= last.y; ++y)
        for (uint x = p.x; x <= last.x; ++x) sum += scratch.sums[to + y * grid.x + x];
      storeLevel(level, p, sum / footprintArea(level, p));
    }
  }
}

void main() {
  uvec2 tile = gl_WorkGroupID.xy;
  uvec2 t = gl_LocalInvocationID.xy;
  uvec2 origin = tile * kToksvigMipTileSize + t * 4u;

  // 4 x 4 base texels: level 0, and the four level-1 sums they make.
  vec4 sums1[4] = vec4[4](vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0));
  for (uint v = 0u; v < 4u; ++v) {
    for (uint u = 0u; u < 4u; ++u) {
      uvec2 p = origin + uvec2(u, v);
      if (p.x < pc.width && p.y < pc.height) {
        vec4 n = decodeBase(ivec2(p));
        storeLevel(0u, p, n);
        sums1[(v >> 1u) * 2u + (u >> 1u)] += n;
      }
    }
  }
  vec4 sum2 = vec4(0.0);
  for (uint k = 0u; k < 4u; ++k) {
    emit(1u, origin / 2u + uvec2(k & 1u, k >> 1u), sums1[k]);
    sum2 += sums1[k];
  }
  emit(2u, origin / 4u, sum2);
  sums2[t.y][t.x] = sum2;
  barrier();

  if (t.x < 8u && t.y < 8u) {
    vec4 sum = sums2[2u * t.y][2u * t.x] + sums2[2u * t.y][2u * t.x + 1u] + sums2[2u * t.y + 1u][2u * t.x] +
               sums2[2u * t.y + 1u][2u * t.x + 1u];
    emit(3u, tile * 8u + t, sum);
    sums3[t.y][t.x] = sum;
  }
  barrier();
  if (t.x < 4u && t.y < 4u) {
    vec4 sum = sums3[2u * t.y][2u * t.x] + sums3[2u * t.y][2u * t.x + 1u] + sums3[2u * t.y + 1u][2u * t.x] +
               sums3[2u * t.y + 1u][2u * t.x + 1u];
    emit(4u, tile * 4u + t, sum);
    sums4[t.y][t.x] = sum;
  }
  barrier();
  if (t.x < 2u && t.y < 2u) {
    vec4 sum = sums4[2u * t.y][2u * t.x] + sums4[2u * t.y][2u * t.x + 1u] + sums4[2u * t.y + 1u][2u * t.x] +
               sums4[2u * t.y + 1u][2u * t.x + 1u];
    emit(5u, tile * 2u + t, sum);
    sums5[t.y][t.x] = sum;
  }
  barrier();
  if (t.x == 0u && t.y == 0u) {
    vec4 sum = sums5[0][0] + sums5[0][1] + sums5[1][0] + sums5[1][1];
    emit(6u, tile, sum);
    scratch.sums[tile.y * pc.tilesX + tile.x] = sum;
  }

  // Hand the tile's scratch writes to whichever workgroup finishes last. Each invocation releases its
  // own writes at device scope, the workgroup barrier orders them before invocation 0's counter
  // increment, and that increment is itself acquire-release at device scope: the last group's
  // increment reads every earlier one's, so all their writes happen before what it reads next.
  memoryBarrier(gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsRelease);
  barrier();
  if (t.x == 0u && t.y == 0u) {
    uint finished = atomicAdd(scratch.finishedGroups, 1u, gl_ScopeDevice, gl_StorageSemanticsBuffer,
                              gl_SemanticsAcquireRelease);
    isLastGroup = finished + 1u == pc.tilesX * pc.tilesY;
  }
  barrier();
  if (!isLastGroup) return;
  memoryBarrier(gl_ScopeDevice, gl_StorageSemanticsBuffer, gl_SemanticsAcquire);
  finishChain();
}
