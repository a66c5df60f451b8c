// Helpers for the Toksvig mip tests: synthetic normal maps in every encoding, reading a generator's
// chains back, and the comparison of a GPU chain with the CPU reference at a stated tolerance.
#pragma once

#include <glint/reference/toksvig_mips.h>
#include <glint/toksvig_mip_generator.h>

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace glint::test {

// Unit normals (3 floats a texel): a smooth bumpy field plus per-texel noise, deterministic per seed.
std::vector<float> bumpyNormals(uint32_t width, uint32_t height, uint32_t seed);

// The texels of `normals` in `encoding` (the inverse of the decode; for DirectX maps y is negated first).
std::vector<std::byte> encodeNormals(std::span<const float> normals, NormalEncoding encoding,
                                     GreenConvention green = GreenConvention::openGL);

// Every level of an output chain (an fp16 format with `channels` channels), read back as floats.
// `state` is the state the chain is in; it is left in it.
std::vector<reference::MipLevel> readChain(const MipChainImage& chain, uint32_t channels, const ImageState& state);

// Records one generator run (host texels, outputs left in kTransferSource) and submits it.
Status runOnHost(ToksvigMipGenerator& generator, std::span<const std::byte> pixels,
                 std::span<const float> roughness = {});

// The tolerance the GPU is held to, per value: fp16 storage (relative kRelative of the value) plus the
// GPU's fp32 sums, which can move |Na| by up to kLength (propagated through ft and alpha').
inline constexpr float kRelative = 1e-3f;
inline constexpr float kLength = 2e-6f;

struct ChainError {
  std::vector<std::array<float, 4>> maxError;  // per level and channel, the largest |gpu - reference|
  size_t outside = 0;           // values outside the tolerance
  std::string firstOutside;     // where the first one was, for the test's message
};

// Normals chain (Na.xyz, 1 - |Na|): |gpu - ref| <= kRelative |ref| + kLength per channel.
ChainError compareNormalChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> ref);
// Factor chain (ft, ft s), given the reference normals chain to propagate kLength through ft.
ChainError compareFactorChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> refNormals,
                               float exponent);
// alpha' chain; baseAlphaSquared: per level the alpha^2 chain (1 channel), or empty for `baseAlpha`.
ChainError compareAlphaChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> refNormals,
                              std::span<const reference::MipLevel> alphaSquaredChain, float baseAlpha);

}  // namespace glint::test
