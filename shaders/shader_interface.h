// Constants and push-constant layouts shared by glint's C++ and its GLSL, so the two cannot drift.
// Included by C++ (inside namespace glint::gpu) and by GLSL (GL_GOOGLE_include_directive).
// Only scalars (float, int, uint) in push-constant structs: they have the same layout on both sides.
// GLSL reads a push-constant block once, into a private copy named pc at the top of main:
//   layout(push_constant) uniform Block { WaveStepConstants pushed; };
//   WaveStepConstants pc;  // main: pc = pushed;
// lavapipe fetches each push-constant read lane by lane with a bounds check, and a read inside a
// per-texel function was repeated at every texel (seen in the JIT code; our reading is that the stores
// in between keep LLVM from reusing the value). The copy made the 2048^2 Toksvig chain about 8% faster.
#ifndef GLINT_SHADER_INTERFACE_H
#define GLINT_SHADER_INTERFACE_H

#ifdef __cplusplus
#include <cstdint>
namespace glint::gpu {
using uint = uint32_t;
#define GLINT_CONST inline constexpr
#else
#define GLINT_CONST const
#endif

// ---- self test (a compute pipeline that writes a known pattern; used by the foundation tests) ----
GLINT_CONST uint kSelfTestGroupSize = 8;
struct SelfTestConstants {
  uint width;
  uint height;
  float scale;
  float offset;
};

// ---- WaveSim (lib/wave_sim.cpp, shaders/wave_*.comp) ----
// Edge modes, as glint::WaveBoundary.
GLINT_CONST uint kWaveBoundaryReflective = 0;
GLINT_CONST uint kWaveBoundaryFixed = 1;
GLINT_CONST uint kWaveBoundaryPeriodic = 2;
GLINT_CONST uint kWaveBoundaryAbsorbing = 3;
GLINT_CONST uint kWaveBoundarySponge = 4;
// Workgroup edge of every wave pass but the register-strip blocked step (a specialization constant, so
// this is only the default; that step's workgroup is one row of strips, see kWaveBlockStrip).
GLINT_CONST uint kWaveGroupSize = 16;
// Cells each invocation of the one-step pass (wave_step.comp) and of the publish pass handles, a column
// of them: a workgroup of kWaveGroupSize x kWaveGroupSize invocations covers kWaveGroupSize x
// (kWaveGroupSize * kWaveStepRows) cells.
GLINT_CONST uint kWaveStepRows = 4;

// Specialization constant ids shared by the wave passes.
GLINT_CONST uint kWaveSpecGroupX = 0;
GLINT_CONST uint kWaveSpecGroupY = 1;
GLINT_CONST uint kWaveSpecWidth = 2;
GLINT_CONST uint kWaveSpecHeight = 3;
GLINT_CONST uint kWaveSpecEdgeXMin = 4;
GLINT_CONST uint kWaveSpecEdgeXMax = 5;
GLINT_CONST uint kWaveSpecEdgeYMin = 6;
GLINT_CONST uint kWaveSpecEdgeYMax = 7;
GLINT_CONST uint kWaveSpecSpongeWidth = 8;
GLINT_CONST uint kWaveSpecCellFactors = 9;  // the step reads the cell factor image (sponge, obstacles)
GLINT_CONST uint kWaveSpecBlockLevels = 10;  // the blocked step: the most steps a dispatch advances
GLINT_CONST uint kWaveSpecBlockRows = 11;    // the register strips: rows a strip walks (WaveSimDesc::stripRows)

struct WaveStepConstants {
  float courantSquared;          // k
  float dampingPerStep;          // d
  float murCoefficient;          // (C - 1) / (C + 1), C = sqrt(k)
  float murDiagonalCoefficient;  // the same with C / sqrt(2), for corners between two absorbing edges
  uint flags;                    // kWaveBlockFlag* bits (the one-step pass reads kWaveBlockFlagCount only)
  // The blocked steps (wave_step_blocked*.comp, wave_step_tiled.comp) only:
  uint substeps;                 // steps this dispatch advances, 1..substepsPerDispatch (the strips' kWaveSpecBlockLevels)
  uint firstFootprint;           // footprints landed as the strip or tile loads (kWaveBlockFlagFootprints)
  uint footprintCount;
};
GLINT_CONST uint kWaveBlockFlagCount = 1;       // count non-finite heights (blocked: as the strip or tile loads)
GLINT_CONST uint kWaveBlockFlagFactors = 2;     // read the cell factor image
GLINT_CONST uint kWaveBlockFlagPublish = 4;     // also write the published surface after the last substep
GLINT_CONST uint kWaveBlockFlagFootprints = 8;  // add the queued footprints to h and h_prev first
// Temporal blocking, the CPU kernel (wave_step_blocked.glsl): each invocation advances a strip of kWaveBlockStrip
// columns by kWaveBlockRows, twice or four times as many rows (kWaveSpecBlockRows, WaveSimDesc::stripRows)
// by up to kWaveMaxSubsteps steps in registers (builds of 2, 4 and 8 levels), loading one more column and
// row than its level count on each side; a workgroup is one row of strips (its size a specialization
// constant).
GLINT_CONST uint kWaveBlockStrip = 16;
GLINT_CONST uint kWaveBlockRows = 64;
GLINT_CONST uint kWaveMaxSubsteps = 8;
// The strips' builds of at most this many levels also land the footprints (kWaveBlockFlagFootprints) and
// publish the surface (kWaveBlockFlagPublish), so that a frame of few steps is one dispatch; the deeper
// builds leave both to the disturbance and publish passes. On lavapipe the loop that skips the publish
// in the dispatches that do not publish, and the landing's code, made those dispatches take about 1.5
// times as long (examples/bench/README.md, 2026-12-21, late evening).
GLINT_CONST uint kWaveStripsFrameLevels = 2;
// The GPU kernel (wave_step_tiled.comp): each kWaveGroupSize-square workgroup advances a kWaveBlockTile-
// square tile in shared memory by up to kWaveTileMaxSubsteps steps, loaded with a halo of up to
// kWaveTileMaxSubsteps + 1 cells.
GLINT_CONST uint kWaveBlockTile = 32;
GLINT_CONST uint kWaveTileMaxSubsteps = 4;
GLINT_CONST uint kWaveBlockTileSide = kWaveBlockTile + 2 * (kWaveTileMaxSubsteps + 1);
// Its shared memory: kWaveBlockTilePlanes planes of kWaveBlockTileSide^2 floats (h and h_prev, which
// alternate, and the cell factors). WaveSim checks the device's maxComputeSharedMemorySize against it.
GLINT_CONST uint kWaveBlockTilePlanes = 3;
GLINT_CONST uint kWaveBlockTileSharedBytes = kWaveBlockTilePlanes * kWaveBlockTileSide * kWaveBlockTileSide * 4u;
// The cell factor image holds, per cell, the sponge factor sigma (1 outside a band) or this value
// (any negative) for an obstacle cell.
GLINT_CONST float kWaveObstacleFactor = -1.0;

struct WaveDisturbConstants {
  int originX;  // the dispatch covers [origin, origin + size) of the grid
  int originY;
  uint sizeX;
  uint sizeY;
  uint firstFootprint;  // into the footprint ring buffer
  uint footprintCount;
  uint blend;           // 1: add the blend image's red channel and clear it
  uint obstacles;       // 1: zero obstacle cells (and add nothing there)
  uint bakeFactors;     // 1: write the cell factor image (sponge factor, obstacle mark)
  float spongeStrength;
  float spongeInverseWidth;  // 1 / spongeWidth, multiplied rather than divided so CPU and GPU agree
};

// One footprint in the ring buffer (std430: eight floats, no padding surprises).
struct WaveFootprintData {
  float x;
  float y;
  float cosHeading;
  float sinHeading;
  float inverseRadiusX;
  float inverseRadiusY;
  float scale;
  float reach;  // the half size of the footprint's bounding box plus a cell: beyond it the value is 0
};

// The test probe of shaders/include/glint/water_surface.glsl (test_water_surface_probe.comp).
struct WaveSurfaceProbeConstants {
  uint width;
  uint height;
  float worldSizeX;
  float worldSizeY;
  float heightScale;
};

// ---- specular LUT bake (SpecularLutBaker; one dispatch per layer) ----
GLINT_CONST uint kSpecularLutGroupSize = 8;
GLINT_CONST uint kSpecularLutLayoutSeed = 0;    // the specialization constant's values
GLINT_CONST uint kSpecularLutLayoutWarped = 1;
struct SpecularLutBakeConstants {
  uint width;
  uint height;
  uint layer;
  float exponent;
};

// ---- the GLSL Toksvig and LUT functions under test (tests/test_specular_lut.cpp) ----
GLINT_CONST uint kToksvigFunctionsGroupSize = 64;
GLINT_CONST uint kToksvigFunctionsOutputs = 19;  // floats per case
struct ToksvigFunctionsConstants {
  uint count;
};

// ---- Toksvig mip generator (toksvig_mips_*.comp) ----
GLINT_CONST uint kToksvigMipGroupSize = 16;  // the per-level path's workgroups: 16 x 16 invocations
GLINT_CONST uint kToksvigMipMaxLevels = 16;  // a 32768 x 32768 chain; every per-level array has this many views
// Single pass: a workgroup reduces a tile of 2^6 x 2^6 base texels (4 x 4 per invocation) down to level 6.
GLINT_CONST uint kToksvigMipTileLevels = 6;
GLINT_CONST uint kToksvigMipTileSize = 64;
// How the shader decodes a texel (specialization constant 0).
GLINT_CONST uint kToksvigDecodeUnormXyz = 0;  // x, y, z = 2t - 1 (t already c / (2^bits - 1) from the sampler)
GLINT_CONST uint kToksvigDecodeUnormXy = 1;   // x, y = 2t - 1, z reconstructed
GLINT_CONST uint kToksvigDecodeFloatXyz = 2;  // x, y, z as stored
// Where the base GGX alpha comes from (specialization constant 1).
GLINT_CONST uint kToksvigRoughnessNone = 0;
GLINT_CONST uint kToksvigRoughnessConstant = 1;
GLINT_CONST uint kToksvigRoughnessMap = 2;
struct ToksvigMipConstants {
  uint width;   // of the base level
  uint height;
  uint levelCount;
  uint level;   // per-level path: the level this dispatch writes
  uint tilesX;  // single pass: the workgroup grid
  uint tilesY;
  uint roughnessChannel;
  float exponent;   // Blinn-Phong s of the factor chain
  float baseAlpha;  // constant base GGX alpha
  float greenSign;  // -1 for DirectX-convention maps
  uint renormalize;
  uint roughnessIsPerceptual;
};

#ifdef __cplusplus
}  // namespace glint::gpu
#endif
#endif
