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
GLINT_CONST uint kToksvigFunctionsOutputs = 15;  // floats per case
struct ToksvigFunctionsConstants {
  uint count;
};

#ifdef __cplusplus
}  // namespace glint::gpu
#endif
#endif
