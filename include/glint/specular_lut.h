// glint/specular_lut.h: SpecularLutBaker bakes the Toksvig specular lookup table on the GPU.
//
// The table turns (x, y) = (Na.H, Na.Na) of an unnormalized averaged normal Na into the Toksvig-filtered
// Blinn-Phong highlight toksvig::specularFromDots(x, y, s) (glint/toksvig.h), one layer of a 2D array image
// per exponent s. Two layouts (glint/reference/specular_lut.h states both exactly):
// - SpecularLutLayout::seed, the seed's slide: x along the width, y along the height, texel centres on the
//   end points. Free to look up (one fetch), but coarse where the highlight is sharp.
// - SpecularLutLayout::warped, glint's: the cosine x / sqrt(y) on a log-octave scale along the width and
//   sqrt(Toksvig factor) along the height, per exponent. Costs some ALU per lookup (rsqrt, log2, rsqrt, rcp,
//   sqrt) and is accurate for every exponent.
// Engines look tables up with shaders/include/glint/specular_lut.glsl (toksvigSpecularLutSeed,
// toksvigSpecularLutWarped), binding view() and sampler() as a combined image sampler.
//
// Bilinear lookup error against the analytic function over the reachable domain (0 <= x <= sqrt(y),
// 0 < y <= 1), 128 x 128, measured by reference::measureLookupError (max / RMS):
//
//   s     seed R32F            warped R32F          warped R16F max (store rounds to nearest / toward zero)
//   1     5.9e-2 / 1.5e-3      5.8e-5 / 1.4e-5      2.5e-4 / 5.0e-4
//   8     1.5e-2 / 2.1e-4      6.5e-5 / 1.7e-5      2.5e-4 / 4.9e-4
//   64    7.3e-2 / 3.4e-4      6.8e-5 / 1.3e-5      2.4e-4 / 5.0e-4
//   512   4.1e-1 / 1.4e-3      6.9e-5 / 1.2e-5      2.6e-4 / 5.0e-4
//
// README.md ("Specular LUT") has the full table; tests assert these figures. The seed layout's R16F figures
// equal its R32F ones to two digits: its error is the layout's, not the storage's. Vulkan lets an R16F store
// round either way; lavapipe rounds toward zero.
//
// Needs: shaderStorageImageExtendedFormats (R16F storage; glint's deviceRequirements() asks for it); for
// R32F, linear filtering of VK_FORMAT_R32_SFLOAT, which Vulkan does not guarantee (create fails with
// unsupportedFormat where it is missing; R16F filtering is guaranteed).
//
// record() leaves to the engine to rebind: the compute pipeline, the compute push constants (it writes
// bytes 0..15) and every compute descriptor set (glint binds its set 0 with its own pipeline layout, which
// disturbs the sets bound with an incompatible one). It discards the table's contents, rewrites every layer and leaves the table in
// SpecularLutDesc::finalState. It may be recorded again (nothing changes, but it is correct): its first
// barrier waits for finalState's stages, so between two records the engine must use the table only as
// finalState says.
#pragma once

#include <glint/context.h>
#include <glint/image_state.h>
#include <glint/reference/specular_lut.h>
#include <glint/status.h>
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace glint {

// Read as a sampled texture by the fragment stage: SpecularLutDesc's default final state.
inline constexpr ImageState kSpecularLutSampledByFragment{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};

// The smallest exponent the warped layout takes: below it the end of its cosine axis,
// 1 - 1/sqrt(1 + 126 s), loses its fp32 precision (and is 0 from s of about 5e-10 down).
inline constexpr float kSpecularLutWarpedMinExponent = 1e-3f;

struct SpecularLutDesc {
  // Blinn-Phong exponents, one layer each, in this order: finite and > 0 (the warped layout: at least
  // kSpecularLutWarpedMinExponent), at most maxImageArrayLayers. (The warped layout's error bound is
  // measured for 1..512.)
  std::vector<float> exponents;
  // Texels per layer: 2 .. maxImageDimension2D each.
  uint32_t width = 128;
  uint32_t height = 128;
  // VK_FORMAT_R16_SFLOAT (half the memory; fp16 rounding adds at most 2.4e-4 where stores round to
  // nearest, 4.9e-4 where they round toward zero, as lavapipe's do) or VK_FORMAT_R32_SFLOAT.
  VkFormat format = VK_FORMAT_R16_SFLOAT;
  SpecularLutLayout layout = SpecularLutLayout::warped;
  // The state record() leaves the table in: the layout and the stages and accesses of the engine's reads
  // of it. The layout must be GENERAL, SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL or TRANSFER_SRC_OPTIMAL;
  // neither the stages nor the accesses may be empty, and the stages must be ones the recording queue
  // supports (the default, the fragment stage, needs a graphics queue; on a compute-only queue hand it
  // out as kSampledByCompute or kTransferSource).
  ImageState finalState = kSpecularLutSampledByFragment;
};

class SpecularLutBaker {
 public:
  // Validates the description (the message names the field and value) and the format's features before
  // creating anything. Errors: invalidArgument (a field out of range), unsupportedFormat (the device cannot
  // store or linearly filter the format), vulkanError / outOfMemory. On failure nothing is left allocated.
  static Result<SpecularLutBaker> create(Context& context, const SpecularLutDesc& desc);

  SpecularLutBaker(SpecularLutBaker&&) noexcept;
  SpecularLutBaker& operator=(SpecularLutBaker&&) noexcept;
  SpecularLutBaker(const SpecularLutBaker&) = delete;
  SpecularLutBaker& operator=(const SpecularLutBaker&) = delete;
  ~SpecularLutBaker();  // the GPU must be done with the table and the bake

  // Records the bake of every layer into `cmd` (outside a render pass; compute queue).
  void record(VkCommandBuffer cmd) const;

  // The table: a 2D array image (usage: storage, sampled, transfer source), its 2D-array view over every
  // layer, and the sampler to read it with (bilinear, clamp to edge, no mips).
  VkImage image() const;
  VkImageView view() const;
  VkSampler sampler() const;
  // sampler(), view() and finalState.layout, ready for a VkWriteDescriptorSet of a sampled image (so not
  // with finalState.layout = TRANSFER_SRC_OPTIMAL).
  VkDescriptorImageInfo descriptorImageInfo() const;

  const SpecularLutDesc& desc() const;
  uint32_t layerCount() const;

  struct State;

 private:
  explicit SpecularLutBaker(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace glint
