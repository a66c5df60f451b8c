// glint/reference/toksvig_mips.h: the CPU reference of ToksvigMipGenerator (glint/toksvig_mip_generator.h),
// in plain C++: decode, the averaged mip chain and the maps derived from it. Tools can bake with it
// without a GPU; the tests hold the GPU to it.
//
// The chain (the same contract as the GPU's):
// - Level sizes go as Vulkan's do: level L is max(1, width >> L) x max(1, height >> L), and there are
//   mipLevelCount(width, height) = bit_width(max(width, height)) levels.
// - Each texel of level L is the plain average Na of the decoded base normals in its footprint
//   (mipFootprint below), NOT renormalized. Along each axis the footprint is 2^L base texels, except the
//   last texel of the level, which also takes the rows or columns that floor sizing would otherwise
//   drop: at an odd size the last parent averages three children, weighted by the base texels they
//   cover, so nothing is dropped and every level stays the plain average of the base.
// - A texel holds (Na.x, Na.y, Na.z, 1 - |Na|). The fourth channel is the shortening of the average, not
//   |Na|: in fp16 (the GPU's storage) |Na| just below 1 is stuck on a grid of 4.9e-4, and at high
//   exponents one grid step moves ft a lot (at s = 1024 the first step below 1 takes ft from 1 to 0.67);
//   1 - |Na| keeps fp16's relative precision (about 1e-3 of its value) all the way down to |Na| = 1.
//   |Na| = 1 - A; the Toksvig variance is A / (1 - A). It is 0 for normals that all agree, 1 for normals
//   that cancel, and slightly negative when renormalization is off and base normals are longer than 1
//   (glint/toksvig.h clamps r = |Na|).
// The reference sums in double precision and stores float.
#pragma once

#include <glint/normal_map.h>
#include <glint/status.h>

#include <cstdint>
#include <span>
#include <vector>

namespace glint::reference {

// One level of a mip chain: interleaved floats, rows top to bottom.
struct MipLevel {
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t channels = 0;
  std::vector<float> texels;  // width * height * channels

  float at(uint32_t x, uint32_t y, uint32_t c) const { return texels[(size_t(y) * width + x) * channels + c]; }
  float& at(uint32_t x, uint32_t y, uint32_t c) { return texels[(size_t(y) * width + x) * channels + c]; }
};

// bit_width(max(width, height)): the full chain down to 1 x 1; 0 when either size is 0.
uint32_t mipLevelCount(uint32_t width, uint32_t height);
// max(1, size >> level)
uint32_t mipSize(uint32_t size, uint32_t level);

// The base texels [x0, x1) x [y0, y1) that texel (x, y) of `level` averages.
struct Footprint {
  uint32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
Footprint mipFootprint(uint32_t baseWidth, uint32_t baseHeight, uint32_t level, uint32_t x, uint32_t y);

// The decoded base normals, 3 floats (x, y, z) a texel, after the green convention, the zero/non-finite
// rule and (when asked) renormalization of glint/normal_map.h. Errors: a zero size, a byte count that is
// not width * height * bytesPerTexel(encoding), an encoding value that is not one.
Result<std::vector<float>> decodeNormalMap(const NormalMapPixels& pixels, const NormalDecoding& decoding);

// The box-filtered chain of any interleaved float image: each level the plain average of the base
// texels in its footprint (double sums). Level 0 is the input. width, height > 0 and
// texels.size() == width * height * channels are the caller's to ensure.
std::vector<MipLevel> boxMipChain(uint32_t width, uint32_t height, uint32_t channels, std::span<const float> texels);

// The Toksvig chain of decoded normals (3 floats a texel): 4 channels (Na.xyz, 1 - |Na|).
std::vector<MipLevel> toksvigMipChain(uint32_t width, uint32_t height, std::span<const float> normals);
// Decode, then the chain.
Result<std::vector<MipLevel>> toksvigMipChain(const NormalMapPixels& pixels, const NormalDecoding& decoding);

// Per level, 2 channels: the Toksvig factor ft = toksvig::factor(|Na|, s) and the filtered exponent ft * s,
// for a Blinn-Phong exponent s > 0. |Na| is read from the chain's fourth channel.
std::vector<MipLevel> toksvigFactorMaps(std::span<const MipLevel> chain, float exponent);

// Per level, 1 channel: the GGX alpha' = toksvig::ggxAlpha(alpha, |Na|), i.e. alpha'^2 = alpha^2 + 2 sigma2
// clamped to 1, from one base alpha for the whole map...
std::vector<MipLevel> ggxAlphaMaps(std::span<const MipLevel> chain, float baseAlpha);
// ...or from a roughness map: `alphaSquaredChain` is boxMipChain of its alpha^2 (1 channel, the same size
// as the normal map), so each level's alpha^2 is the average of the base alpha^2 over the same footprint
// (second moments add: the spread of the base lobes and of the normals).
std::vector<MipLevel> ggxAlphaMaps(std::span<const MipLevel> chain, std::span<const MipLevel> alphaSquaredChain);

// alpha^2 of each roughness value (perceptual: r^4, alpha: r^2), values clamped to [0, 1] first; a
// non-finite value reads as 1.
std::vector<float> alphaSquaredFromRoughness(std::span<const float> roughness, RoughnessUnit unit);

}  // namespace glint::reference
