// glint/toksvig_mip_generator.h: normal-map mip chains that keep their variance (Toksvig), on the GPU.
//
// Each level of the chain is the plain average Na of the decoded base normals it covers, NOT
// renormalized: |Na| < 1 says how much the normals under a texel disagree, and glint/toksvig.h turns that
// into the Toksvig factor and a GGX roughness. The exact contract (level sizes, footprints at odd sizes,
// what each channel holds) is glint/reference/toksvig_mips.h, whose CPU functions compute the same chain;
// the GPU matches them within fp16 precision (it sums in fp32 and stores fp16).
//
// Outputs, all owned by the generator, with the full mip chain (Vulkan floor sizing, down to 1 x 1):
// - normalMips(), R16G16B16A16_SFLOAT: (Na.x, Na.y, Na.z, 1 - |Na|). The alpha channel is the shortening of
//   the average, computed from the fp32 average before fp16 storage: fp16 stores 1 - |Na| to about 1e-3
//   of its value down to 6.1e-5 (its smallest normal number) and in steps of 6e-8 below that, while |Na|
//   itself would sit on fp16's 4.9e-4 grid below 1, and one step of that grid is already a large change
//   of ft at high exponents (ft = 1 / (1 + s (1 - r) / r): at s = 1024 the first step below 1 takes ft
//   from 1 to 0.67). The 6e-8 floor moves ft by at most about s * 6e-8: 6e-5 at
//   s = 1024, 4e-3 at the largest exponent fp16 holds (65504). In a
//   shader: na = toksvigNormalFromMip(texel), then toksvigSpecular(na, h, s), both of glint/toksvig.glsl.
//   Its length r = toksvigLengthFromMip(texel) is 1 - A on a single texel; filtering across texels
//   (bilinear, trilinear) averages A, i.e. the shortening within each texel, while the spread between the
//   texels blended is in length(texel.rgb), so the function takes the shorter of 1 - A and that length
//   counted beyond fp16's rounding (toksvig::lengthFromMip says why and what it costs).
// - toksvigFactorMips() when desc.exponent > 0, R16G16_SFLOAT: (ft, ft * s) for that Blinn-Phong exponent.
// - ggxAlphaMips() when desc.roughness != none, R16_SFLOAT: GGX alpha' with alpha'^2 = alpha^2 + 2 sigma2,
//   clamped to 1 (alpha = perceptual roughness squared, glint/toksvig.h). With a roughness map, alpha^2
//   is averaged over each texel's footprint like the normals, then the normals' variance is added.
// Images have usage STORAGE | SAMPLED | TRANSFER_SRC, optimal tiling, one layer, exclusive to the queue
// family of the Context. Their views (viewType 2D, every level) are there for the engine to bind.
//
// Input: the normal map (and a roughness map) either as the engine's VkImage, given at create time and
// read by each record() (it is sampled, never written), or as host texels given to record().
//
// What record() leaves to the engine to rebind: the compute pipeline, the push constants and every
// compute descriptor set (glint binds its set 0 with its own pipeline layout, which disturbs the sets
// bound with an incompatible one). It records outside a render pass; it never submits or waits.
// Each command buffer a record() went into must be submitted, once and in record order: the generator
// tracks its images' states, and which host texels it has uploaded, when it records, not when the GPU
// runs the work (a record with empty hostPixels samples the upload an earlier record made). A command
// buffer the engine drops after recording is still submitted, or the generator is made again.
// Thread safety: externally synchronized, like every glint object.
#pragma once

#include <glint/context.h>
#include <glint/image_state.h>
#include <glint/normal_map.h>
#include <glint/status.h>
#include <vulkan/vulkan_core.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

namespace glint {

// One mip level and array layer of an image the engine owns and glint only samples. The generator makes
// its own view of it (in `format`) and keeps it until it is destroyed: the image must outlive the
// generator and stay at this size and format.
struct EngineImage {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;  // the image's format (optimal tiling)
  VkImageUsageFlags usage = 0;            // the usage it was created with: needs VK_IMAGE_USAGE_SAMPLED_BIT
  uint32_t width = 0;                     // of `mipLevel`
  uint32_t height = 0;
  uint32_t mipLevel = 0;
  uint32_t arrayLayer = 0;
};

enum class MipSource : uint32_t {
  host,         // texels given to each record() (ToksvigMipRecordDesc::hostPixels)
  engineImage,  // ToksvigMipGeneratorDesc::sourceImage
};

enum class RoughnessSource : uint32_t {
  none,         // no GGX output
  constant,     // one base alpha for the whole map (ToksvigMipGeneratorDesc::baseAlpha)
  host,         // a roughness value per base texel given to each record() (hostRoughness)
  engineImage,  // ToksvigMipGeneratorDesc::roughnessImage, one channel of it
};

// The two GPU algorithms; both give the same chain. singlePass is one dispatch for the whole chain
// (each workgroup reduces a 64 x 64 tile to level 6; the last workgroup to finish, found with an atomic
// counter in a scratch buffer, completes the edges and the levels above). perLevel is one dispatch per
// level with an fp32 copy of every level. On lavapipe the single pass takes about a third of the time
// of the per-level path for host RGBA8 / RGB8 texels without a roughness map, which it reads four to a
// fetch; other sources it reads a texel a fetch, about 15% slower (a 2048 x 2048 map, 2026-12-13:
// examples/bench/README.md, "What changed, and what did not pay"). A map whose sides are multiples of
// 64 has no tile partly outside it, and its single pass skips the per-texel bounds tests, which lavapipe
// would run for every texel: 3-9% of a 2048 x 2048 chain there (2026-12-21).
enum class MipPath : uint32_t { singlePass, perLevel };

struct ToksvigMipGeneratorDesc {
  // Of the base level. Each from 1 to the device's maxImageDimension2D.
  uint32_t width = 0;
  uint32_t height = 0;
  NormalDecoding decoding;

  MipSource source = MipSource::host;
  // For MipSource::engineImage: width x height, a format that matches decoding.encoding (see
  // glint/normal_map.h; never an sRGB format: sRGB decoding would bend the normals), SAMPLED usage.
  EngineImage sourceImage;

  // > 0: also the Toksvig factor chain for this Blinn-Phong exponent (at most 65504, the largest fp16).
  float exponent = 0.0f;

  RoughnessSource roughness = RoughnessSource::none;
  float baseAlpha = 0.5f;  // RoughnessSource::constant: GGX alpha in [0, 1]
  // RoughnessSource::engineImage: width x height, in a UNORM or float colour format the device can
  // sample (BC, ETC2, EAC and ASTC included; not sRGB, integer, SNORM, depth, stencil or A8:
  // unsupportedFormat).
  EngineImage roughnessImage;
  uint32_t roughnessChannel = 0;  // engineImage: which channel (0..3) holds roughness (glTF: 1, green)
  RoughnessUnit roughnessUnit = RoughnessUnit::perceptual;  // of host and engine roughness maps

  MipPath path = MipPath::singlePass;
  // MipPath::singlePass: the side of the block of base texels one invocation reduces on its own before
  // the workgroup shares sums: 4 (256 invocations a workgroup, what GPUs want), 8 (64) or 16 (16). On
  // CPU devices such as lavapipe every workgroup barrier costs in proportion to the invocations, and 8
  // measured fastest there. 0: 8 on a VK_PHYSICAL_DEVICE_TYPE_CPU device, else 4. The result does not
  // depend on it.
  uint32_t singlePassBlockSide = 0;
};

struct ToksvigMipRecordDesc {
  // MipSource::engineImage: the state the source image is in when the command buffer gets here (the
  // layout must not be UNDEFINED: that would discard the map; its access must name the engine's last
  // writes unless a fence or semaphore already made them visible), and the state to leave it in (its
  // stages named, and its accesses too when the layout is not SHADER_READ_ONLY_OPTIMAL: moving the map
  // back is a write only those accesses see). Between the two, glint holds it in
  // SHADER_READ_ONLY_OPTIMAL for compute sampling.
  ImageState sourceBefore;
  ImageState sourceAfter;
  // RoughnessSource::engineImage: the same for the roughness image.
  ImageState roughnessBefore;
  ImageState roughnessAfter;

  // MipSource::host: the base texels (NormalMapPixels layout: width * height * bytesPerTexel(encoding)
  // bytes, rows top to bottom). They are copied at record time into the generator's one staging buffer,
  // and this command buffer uploads them: the GPU must be done with the previous record that uploaded
  // texels before record() is called with new ones. Empty: reuse the texels of the last upload.
  std::span<const std::byte> hostPixels;
  // RoughnessSource::host: width * height roughness values in roughnessUnit, the same rules.
  std::span<const float> hostRoughness;

  // The state every output image is left in (and that the engine reads it in until the next record):
  // layout GENERAL, SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL or TRANSFER_SRC_OPTIMAL, and the stages
  // and accesses of those reads, neither empty.
  ImageState outputsAfter = kSampledByVertexAndFragment;
};

// An output chain: every level, one layer.
struct MipChainImage {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t mipLevels = 0;
};

class ToksvigMipGenerator {
 public:
  // Validates the whole description before creating anything (errors name the field and value:
  // invalidArgument for sizes, ranges, a null or mis-sized engine image or missing usage;
  // unsupportedFormat for an engine image format that does not match the encoding or that this
  // device cannot sample; missingFeature when the device's descriptor limits are too small). Then
  // creates the outputs, scratch, staging and pipelines; on any failure nothing is left allocated.
  static Result<ToksvigMipGenerator> create(Context& context, const ToksvigMipGeneratorDesc& desc);

  ToksvigMipGenerator(ToksvigMipGenerator&&) noexcept;
  ToksvigMipGenerator& operator=(ToksvigMipGenerator&&) noexcept;
  ToksvigMipGenerator(const ToksvigMipGenerator&) = delete;
  ToksvigMipGenerator& operator=(const ToksvigMipGenerator&) = delete;
  ~ToksvigMipGenerator();  // the GPU must be done with every record

  // Records the whole chain (and the derived chains) into `cmd`, with every barrier it needs: the
  // engine needs none of its own around it. Checks `record` first (invalidArgument: host texels of the
  // wrong size or none uploaded yet, an UNDEFINED layout, an output layout the outputs cannot be in) and
  // records nothing when it fails.
  Status record(VkCommandBuffer cmd, const ToksvigMipRecordDesc& record);

  const MipChainImage& normalMips() const;
  const MipChainImage& toksvigFactorMips() const;  // image VK_NULL_HANDLE unless desc.exponent > 0
  const MipChainImage& ggxAlphaMips() const;       // image VK_NULL_HANDLE unless desc.roughness != none
  uint32_t levelCount() const;
  MipPath path() const;
  // The state the outputs are in: after the last record, its outputsAfter; before any, UNDEFINED.
  const ImageState& outputState() const;

  struct State;

 private:
  explicit ToksvigMipGenerator(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace glint
