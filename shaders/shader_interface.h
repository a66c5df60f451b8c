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
