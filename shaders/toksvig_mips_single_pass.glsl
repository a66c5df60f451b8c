// The body of toksvig_mips_single_pass.comp and toksvig_mips_single_pass_packed.comp (which defines
// GLINT_TOKSVIG_PACKED_SOURCE: host RGBA8 texels uploaded four to an RGBA32UI texel, see below), of
// their _normals builds (GLINT_TOKSVIG_NORMALS_ONLY, see GLINT_STORES_FACTOR) and of those builds'
// _no_edges versions (GLINT_TOKSVIG_NO_TILE_EDGES, see kTileEdges).
#ifndef GLINT_TOKSVIG_MIPS_SINGLE_PASS_GLSL
#define GLINT_TOKSVIG_MIPS_SINGLE_PASS_GLSL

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
// merges the edge texels and builds levels 7 and up from the level-6 sums, each real texel from its
// children in the level below as the per-level path does. Every level is the plain
// average of the base texels it covers, like the reference and the per-level path.
layout(binding = 2, rgba16f) uniform writeonly image2D normalMips[kToksvigMipMaxLevels];
layout(binding = 3, rg16f) uniform writeonly image2D factorMips[kToksvigMipMaxLevels];
layout(binding = 4, r16f) uniform writeonly image2D alphaMips[kToksvigMipMaxLevels];

// Coherent: written by every workgroup, read by the last one.
layout(binding = 5, std430) coherent buffer Scratch {
  uint finishedGroups;
  uint padding[3];
  // tiles (level-6 sums, tilesX * tilesY), then level 7 (its real grid; levels 8.. reuse the two regions
  // in turn), then the edge lists of levels 1..6 (for each level: two columns of its virtual height,
  // then two rows of its virtual width)
  vec4 sums[];
} scratch;

// Each invocation reduces kBlocks x kBlocks blocks of 4 x 4 base texels on its own; the workgroup is
// 64 / (4 kBlocks) invocations a side. 1 suits GPUs (256 invocations); on CPU devices such as lavapipe
// every workgroup barrier resumes each of the workgroup's subgroups in turn, so fewer invocations and
// barriers pay: 2 (64 invocations, 3 barriers) measured fastest there.
layout(constant_id = 3) const uint kBlocks = 1u;
layout(constant_id = 4) const uint kSide = 16u;  // 64 / (4 kBlocks), the workgroup size
// The chain's shape, fixed by the size at create time, so that lavapipe compiles only what the map needs:
// its level count (the levels the last workgroup's store switch has cases for), and whether any tile
// level (1..6) has a last column or row that takes a virtual texel from beyond its tile (never for a
// power-of-two map; then the edge lists are never written or read).
layout(constant_id = 5) const uint kLevelCount = kToksvigMipMaxLevels;
layout(constant_id = 6) const bool kTileEdgesConstant = true;
// Whether every tile lies wholly inside the image (both sides multiples of kToksvigMipTileSize, as most
// maps' are): then no texel of the tile levels needs a bounds test or lies outside its level's grid,
// and lavapipe, which runs both sides of every test, runs none of them (3-9% of a 2048^2 chain).
layout(constant_id = 7) const bool kAllTilesInterior = false;
// The _no_edges builds (GLINT_TOKSVIG_NO_TILE_EDGES), for maps without tile edges, hold none of the
// edge-list code: like the normals-only builds, they are cheaper for lavapipe to create.
#ifdef GLINT_TOKSVIG_NO_TILE_EDGES
const bool kTileEdges = false;
#else
#define kTileEdges kTileEdgesConstant
#endif
layout(local_size_x_id = 4, local_size_y_id = 4) in;

// The tile's sums of levels 2..5 (those above the invocations' own), rows of 16, 8, 4 and 2.
shared vec4 sums2[256];
shared vec4 sums3[64];
shared vec4 sums4[16];
shared vec4 sums5[4];

// One step of the tile's reduction: level `level` (width x width texels of the tile) from the level below.
#define GLINT_REDUCE(below, to, width, level)                                                        \
  if (t.x < width && t.y < width) {                                                                  \
    uint first = 4u * width * t.y + 2u * t.x;                                                        \
    vec4 sum = below[first] + below[first + 1u] + below[first + 2u * width] + below[first + 2u * width + 1u]; \
    GLINT_EMIT(level, tile * width + t, sum)                                                         \
    to[t.y * width + t.x] = sum;                                                                     \
  }
shared bool isLastGroup;

uint virtualSize(uint size, uint level) { return (size + (1u << level) - 1u) >> level; }
uvec2 virtualSize2(uint level) { return uvec2(virtualSize(pc.width, level), virtualSize(pc.height, level)); }
uvec2 mipSize2(uint level) { return uvec2(mipSize(pc.width, level), mipSize(pc.height, level)); }

// Where the edge lists of tile level `level` (1..6) start in scratch.sums: after the tiles' level-6 sums
// and the level-7 sums (see finishChain). Computed once per invocation (main), since every store site
// would otherwise inline the loop.
uint edgeStart[kToksvigMipTileLevels + 1u];
void computeEdgeStarts() {
  uvec2 seventh = mipSize2(kToksvigMipTileLevels + 1u);
  uint offset = pc.tilesX * pc.tilesY + (pc.levelCount > kToksvigMipTileLevels + 1u ? seventh.x * seventh.y : 0u);
  [[dont_unroll]] for (uint l = 1u; l <= kToksvigMipTileLevels; ++l) {
    edgeStart[l] = offset;
    offset += 2u * (virtualSize(pc.width, l) + virtualSize(pc.height, l));
  }
}
uint edgeOffset(uint level) { return edgeStart[level]; }
// Column k (0: the last real column, 1: the virtual one after it), virtual row y.
uint edgeColumn(uint level, uint k, uint y) { return edgeOffset(level) + 2u * y + k; }
// Row k, virtual column x.
uint edgeRow(uint level, uint x, uint k) { return edgeOffset(level) + 2u * virtualSize(pc.height, level) + k * virtualSize(pc.width, level) + x; }

// The last workgroup stores tile levels (1..6) only for their edge texels, which maps without tile
// edges (kTileEdges false: power-of-two maps among others) have none of: then those cases compile to
// nothing.
#define GLINT_STORE_CASE(images, i, value) \
  case i: if (i < kLevelCount && (kTileEdges || i > kToksvigMipTileLevels)) imageStore(images[i], q, value); break;
#define GLINT_STORE(images, value)                                                                          \
  switch (level) {                                                                                          \
    GLINT_STORE_CASE(images, 0, value) GLINT_STORE_CASE(images, 1, value) GLINT_STORE_CASE(images, 2, value)    \
    GLINT_STORE_CASE(images, 3, value) GLINT_STORE_CASE(images, 4, value) GLINT_STORE_CASE(images, 5, value)    \
    GLINT_STORE_CASE(images, 6, value) GLINT_STORE_CASE(images, 7, value) GLINT_STORE_CASE(images, 8, value)    \
    GLINT_STORE_CASE(images, 9, value) GLINT_STORE_CASE(images, 10, value) GLINT_STORE_CASE(images, 11, value)  \
    GLINT_STORE_CASE(images, 12, value) GLINT_STORE_CASE(images, 13, value) GLINT_STORE_CASE(images, 14, value) \
    GLINT_STORE_CASE(images, 15, value)                                                                     \
  }

// Which outputs the stores may write. In the _normals builds (GLINT_TOKSVIG_NORMALS_ONLY: no factor
// chain, no roughness) the SPIR-V holds no factor or alpha store at all. Code behind a false specialization
// constant is not free on lavapipe at pipeline creation: the normals-only build made the first
// generator's pipeline about a third cheaper to create (examples/bench/README.md).
#ifdef GLINT_TOKSVIG_NORMALS_ONLY
#define GLINT_STORES_FACTOR false
#define GLINT_STORES_ALPHA false
#else
#define GLINT_STORES_FACTOR kWriteFactor
#define GLINT_STORES_ALPHA (kRoughness != kToksvigRoughnessNone)
#endif

// The images are indexed by constants only (a switch): dynamic indexing of storage image arrays is a
// device feature glint does not ask for.
void storeLevel(uint level, uvec2 p, vec4 mean) {
  ivec2 q = ivec2(p);
  GLINT_STORE(normalMips, normalTexel(mean))
  if (GLINT_STORES_FACTOR) { GLINT_STORE(factorMips, factorTexel(mean)) }
  if (GLINT_STORES_ALPHA) { GLINT_STORE(alphaMips, alphaTexel(mean)) }
}

// Stores with a constant level: the image is picked at compile time. Every call of a function is
// inlined, and a switch over the levels at each of the ~70 sites that store made the shader lavapipe
// compiles about ten times larger (its pipeline took 190-270 ms to create).
#define GLINT_STORE_AT(L, p, mean)                                                  \
  {                                                                                 \
    ivec2 q_ = ivec2(p);                                                            \
    vec4 mean_ = (mean);                                                            \
    imageStore(normalMips[L], q_, normalTexel(mean_));                              \
    if (GLINT_STORES_FACTOR) imageStore(factorMips[L], q_, factorTexel(mean_));     \
    if (GLINT_STORES_ALPHA) imageStore(alphaMips[L], q_, alphaTexel(mean_));        \
  }

// A virtual texel's sum, from the tile that holds it: true when the real texel is wholly this virtual
// texel (the caller stores it); otherwise it is outside the chain, or it also takes a virtual texel from
// beyond the tile and goes to the edge lists.
bool isWholeTexel(uint level, uvec2 v, vec4 sum) {
  if (kAllTilesInterior) return true;  // and no tile edges (kTileEdges is false for such maps)
  uvec2 grid = virtualSize2(level);
  if (level >= pc.levelCount || v.x >= grid.x || v.y >= grid.y) return false;
  uvec2 size = mipSize2(level);
  bool mergeX = kTileEdges && grid.x > size.x && v.x + 1u >= size.x;
  bool mergeY = kTileEdges && grid.y > size.y && v.y + 1u >= size.y;
  if (mergeX) {
    scratch.sums[edgeColumn(level, v.x - (size.x - 1u), v.y)] = sum;
  } else if (mergeY) {
    scratch.sums[edgeRow(level, v.x, v.y - (size.y - 1u))] = sum;
  }
  return !mergeX && !mergeY;
}
#define GLINT_EMIT(L, v, sum)                                                         \
  {                                                                                   \
    uvec2 v_ = (v);                                                                   \
    vec4 sum_ = (sum);                                                                \
    if (isWholeTexel(L, v_, sum_)) GLINT_STORE_AT(L, v_, sum_ / footprintArea(L, v_)) \
  }

// A level-6 texel's sum from the tiles' sums: its own tile's, and on a last column or row that takes a
// virtual texel from beyond its tile (tile-edge maps only), the next tile's too.
vec4 levelSixSum(uvec2 c) {
  if (!kTileEdges) return scratch.sums[c.y * pc.tilesX + c.x];
  uvec2 size = mipSize2(kToksvigMipTileLevels);
  uvec2 last = uvec2(c.x + 1u == size.x ? pc.tilesX - 1u : c.x, c.y + 1u == size.y ? pc.tilesY - 1u : c.y);
  vec4 sum = vec4(0.0);
  for (uint y = c.y; y <= last.y; ++y)
    for (uint x = c.x; x <= last.x; ++x) sum += scratch.sums[y * pc.tilesX + x];
  return sum;
}

// The last workgroup: the merged edge texels of levels 1..6 (tile-edge maps only), then levels 7 and up.
// Each texel above the tiles sums its children in the level below, as the per-level path does: 2 x 2,
// and 3 on the last column or row of a level whose size is odd. A level's sums go to scratch for the
// next one, alternately after the tiles' sums and over them (level 8 and up no longer need those).
// One store site for every level (storeLevel expands to a switch over the levels: one call site keeps
// the shader small, and its compilation quick).
void finishChain() {
  const uint invocations = kSide * kSide;
  uint self = gl_LocalInvocationIndex;
  if (kTileEdges) {
    for (uint level = 1u; level <= kToksvigMipTileLevels && level < pc.levelCount; ++level) {
      // The last column and then the last row, where they take a virtual texel from beyond a tile.
      uvec2 grid = virtualSize2(level);
      uvec2 size = mipSize2(level);
      bool mergeX = grid.x > size.x;
      bool mergeY = grid.y > size.y;
      uint columnTexels = mergeX ? size.y : 0u;
      uint texels = columnTexels + (mergeY ? (mergeX ? size.x - 1u : size.x) : 0u);
      for (uint i = self; i < texels; i += invocations) {
        uvec2 p;
        vec4 sum = vec4(0.0);
        if (i < columnTexels) {
          p = uvec2(size.x - 1u, i);
          uint rows = mergeY && i + 1u == size.y ? 2u : 1u;
          for (uint k = 0u; k < rows; ++k)
            sum += scratch.sums[edgeColumn(level, 0u, p.y + k)] + scratch.sums[edgeColumn(level, 1u, p.y + k)];
        } else {
          p = uvec2(i - columnTexels, size.y - 1u);
          sum = scratch.sums[edgeRow(level, p.x, 0u)] + scratch.sums[edgeRow(level, p.x, 1u)];
        }
        storeLevel(level, p, sum / footprintArea(level, p));
      }
    }
  }
  uint from = 0u, to = pc.tilesX * pc.tilesY;
  for (uint level = kToksvigMipTileLevels + 1u; level < pc.levelCount; ++level) {
    uvec2 size = mipSize2(level);
    uvec2 below = mipSize2(level - 1u);
    for (uint i = self; i < size.x * size.y; i += invocations) {
      uvec2 p = uvec2(i % size.x, i / size.x);
      uvec2 first = 2u * p;
      uvec2 end = uvec2(p.x + 1u == size.x ? below.x : first.x + 2u, p.y + 1u == size.y ? below.y : first.y + 2u);
      vec4 sum = vec4(0.0);
      for (uint y = first.y; y < end.y; ++y)
        for (uint x = first.x; x < end.x; ++x)
          sum += level == kToksvigMipTileLevels + 1u ? levelSixSum(uvec2(x, y)) : scratch.sums[from + y * below.x + x];
      scratch.sums[to + i] = sum;
      storeLevel(level, p, sum / footprintArea(level, p));
    }
    memoryBarrierBuffer();
    barrier();
    uint read = to;
    to = from;
    from = read;
  }
}

// Whether the workgroup's tile lies wholly inside the image: then no texel needs the bounds test.
bool interiorTile;

#ifdef GLINT_TOKSVIG_PACKED_SOURCE
// Host RGBA8 texels, four consecutive texels of a row in one RGBA32UI texel (x: the leftmost). On
// lavapipe a texel fetch costs about as much as decoding and storing the texel it returns, and a
// 2048 x 2048 map took half as long to decode with one fetch for four texels. No roughness map here.
layout(binding = 0) uniform usampler2D packedSource;

// Decodes base texel p from its RGBA8 word (zero outside the image) and writes it as level 0.
vec4 packedTexel(uint word, uvec2 p) {
  if (!(kAllTilesInterior || interiorTile) && (p.x >= pc.width || p.y >= pc.height)) return vec4(0.0);
  vec4 n = vec4(decodeNormal(unpackUnorm4x8(word)), 0.0);
  GLINT_STORE_AT(0, p, n)
  return n;
}

// The 4 x 4 base texels at `at` (x a multiple of 4): level 0, the four level-1 texels they make, and
// their sum. Two rows at a time: one fetch per row gives two level-1 texels. The texels of a row pair
// go through a loop, not written out: one copy of the decode and store instead of eight made the
// pipeline about 30% cheaper to create on lavapipe, and the chain no slower (examples/bench/README.md).
vec4 baseBlock(uvec2 at) {
  vec4 sum = vec4(0.0);
  [[dont_unroll]] for (uint half_ = 0u; half_ < 2u; ++half_) {
    uvec2 p = at + uvec2(0u, 2u * half_);
    const bool interior = kAllTilesInterior || interiorTile;
    bool inside = interior || p.x < pc.width;
    uvec4 top = inside && (interior || p.y < pc.height) ? texelFetch(packedSource, ivec2(p.x >> 2u, p.y), 0) : uvec4(0u);
    uvec4 bottom = inside && (interior || p.y + 1u < pc.height) ? texelFetch(packedSource, ivec2(p.x >> 2u, p.y + 1u), 0) : uvec4(0u);
    vec4 left = vec4(0.0), right = vec4(0.0);
    [[dont_unroll]] for (uint k = 0u; k < 4u; ++k) {
      vec4 column = packedTexel(top[k], p + uvec2(k, 0u)) + packedTexel(bottom[k], p + uvec2(k, 1u));
      if (k < 2u) left += column; else right += column;
    }
    GLINT_EMIT(1, p / 2u, left)
    GLINT_EMIT(1, p / 2u + uvec2(1u, 0u), right)
    sum += left + right;
  }
  return sum;
}
#else
// Decodes base texel p (zero outside the image) and writes it as level 0.
vec4 baseTexel(uvec2 p) {
  if (!(kAllTilesInterior || interiorTile) && (p.x >= pc.width || p.y >= pc.height)) return vec4(0.0);
  vec4 n = decodeBase(ivec2(p));
  GLINT_STORE_AT(0, p, n)
  return n;
}

// The sum of the 2 x 2 base texels at q (a level-1 virtual texel), in a loop (see baseBlock).
vec4 baseQuad(uvec2 q) {
  vec4 sum = vec4(0.0);
  [[dont_unroll]] for (uint k = 0u; k < 4u; ++k) sum += baseTexel(q + uvec2(k & 1u, k >> 1u));
  return sum;
}

// The 4 x 4 base texels at `at`: level 0, the four level-1 texels they make, and their sum.
vec4 baseBlock(uvec2 at) {
  vec4 sum = vec4(0.0);
  [[dont_unroll]] for (uint q = 0u; q < 4u; ++q) {
    uvec2 corner = at + 2u * uvec2(q & 1u, q >> 1u);
    vec4 quad = baseQuad(corner);
    GLINT_EMIT(1, corner / 2u, quad)
    sum += quad;
  }
  return sum;
}
#endif

void main() {
  pc = pushed;
  uvec2 tile = gl_WorkGroupID.xy;
  uvec2 t = gl_LocalInvocationID.xy;
  uvec2 origin = tile * kToksvigMipTileSize + t * (4u * kBlocks);
  computeEdgeStarts();
  interiorTile = all(lessThanEqual((tile + 1u) * kToksvigMipTileSize, uvec2(pc.width, pc.height)));

  // The invocation's kBlocks x kBlocks blocks of 4 x 4 base texels, in Morton order so that every four
  // consecutive blocks make one level-3 texel. Sums accumulate in plain variables.
  vec4 sum3 = vec4(0.0), top = vec4(0.0);
  [[dont_unroll]] for (uint j = 0u; j < kBlocks * kBlocks; ++j) {
    uvec2 b = uvec2((j & 1u) | ((j >> 1u) & 2u), ((j >> 1u) & 1u) | ((j >> 2u) & 2u));
    vec4 sum2 = baseBlock(origin + 4u * b);
    GLINT_EMIT(2, origin / 4u + b, sum2)
    sum3 += sum2;
    if (kBlocks == 1u) {
      top = sum3;
    } else if ((j & 3u) == 3u) {
      GLINT_EMIT(3, origin / 8u + b / 2u, sum3)
      top += sum3;
      sum3 = vec4(0.0);
    }
  }
  // The invocation's own texel is at level 2 (1 block), 3 (2 x 2) or 4 (4 x 4 blocks).
  if (kBlocks == 4u) GLINT_EMIT(4, origin / 16u, top)

  // The rest of the tile, up to level 6, through shared memory: each step halves the side. Written out
  // step by step (not looped) so that every level is a constant where it is stored.
  if (kBlocks == 1u) sums2[t.y * 16u + t.x] = top;
  else if (kBlocks == 2u) sums3[t.y * 8u + t.x] = top;
  else sums4[t.y * 4u + t.x] = top;
  barrier();
  if (kBlocks == 1u) {
    GLINT_REDUCE(sums2, sums3, 8u, 3)
    barrier();
  }
  if (kBlocks <= 2u) {
    GLINT_REDUCE(sums3, sums4, 4u, 4)
    barrier();
  }
  GLINT_REDUCE(sums4, sums5, 2u, 5)
  barrier();
  if (t.x == 0u && t.y == 0u) {
    vec4 sum = sums5[0] + sums5[1] + sums5[2] + sums5[3];
    GLINT_EMIT(6, tile, sum)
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

#endif
