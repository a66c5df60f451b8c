// Constants and push-constant layouts shared by glint's C++ and its GLSL, so the two cannot drift.
// Included by C++ (inside namespace glint::gpu) and by GLSL (GL_GOOGLE_include_directive).
// Only scalars (float, int, uint) in push-constant structs: they have the same layout on both sides.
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
// Workgroup edge of every wave pass (a specialization constant, so this is only the default).
GLINT_CONST uint kWaveGroupSize = 16;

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
GLINT_CONST uint kWaveSpecObstacles = 9;
GLINT_CONST uint kWaveSpecCountNonFinite = 10;

struct WaveStepConstants {
  float courantSquared;          // k
  float dampingPerStep;          // d
  float murCoefficient;          // (C - 1) / (C + 1), C = sqrt(k)
  float murDiagonalCoefficient;  // the same with C / sqrt(2), for corners between two absorbing edges
  float spongeStrength;
  float spongeInverseWidth;      // 1 / spongeWidth, multiplied rather than divided so CPU and GPU agree
};

struct WaveDisturbConstants {
  int originX;  // the dispatch covers [origin, origin + size) of the grid
  int originY;
  uint sizeX;
  uint sizeY;
  uint firstFootprint;  // into the footprint ring buffer
  uint footprintCount;
  uint blend;           // 1: add the blend image's red channel and clear it
  uint obstacles;       // 1: zero obstacle cells (and add nothing there)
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
  float unused;
};

// The test probe of shaders/include/glint/water_surface.glsl (test_water_surface_probe.comp).
struct WaveSurfaceProbeConstants {
  uint width;
  uint height;
  float worldSizeX;
  float worldSizeY;
  float heightScale;
};

#ifdef __cplusplus
}  // namespace glint::gpu
#endif
#endif
