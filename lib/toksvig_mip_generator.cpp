#include <glint/reference/toksvig_mips.h>
#include <glint/toksvig_mip_generator.h>
#include <glint_shaders/toksvig_mips_per_level_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_normals_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_normals_no_edges_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_packed_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_packed_normals_comp.spv.h>
#include <glint_shaders/toksvig_mips_single_pass_packed_normals_no_edges_comp.spv.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "pipelines.h"
#include "resources.h"
#include "shader_interface.h"
#include "sync.h"

namespace glint {

static_assert(sizeof(gpu::ToksvigMipConstants) == 48, "ToksvigMipConstants must match its GLSL layout");

namespace {

constexpr const char* kDesc = "ToksvigMipGeneratorDesc";
constexpr uint32_t kBindingSource = 0, kBindingRoughness = 1, kBindingNormals = 2, kBindingFactor = 3,
                   kBindingAlpha = 4, kBindingScratch = 5, kBindingAveragesBelow = 5, kBindingAverages = 6;
constexpr VkFormat kNormalsFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kFactorFormat = VK_FORMAT_R16G16_SFLOAT;
constexpr VkFormat kAlphaFormat = VK_FORMAT_R16_SFLOAT;
constexpr VkFormat kAveragesFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr float kLargestHalf = 65504.0f;

// Where the source is between the barriers of a record: sampled by compute shaders.
constexpr ImageState kSampled = kSampledByCompute;
constexpr ImageState kStorageWrite{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                   VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
constexpr ImageState kStorageReadWrite{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                       VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
constexpr ImageState kUploadDestination{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                                        VK_ACCESS_2_TRANSFER_WRITE_BIT};

std::string formatName(VkFormat format) {
  switch (format) {
    case VK_FORMAT_UNDEFINED: return "VK_FORMAT_UNDEFINED";
    case VK_FORMAT_R8_UNORM: return "VK_FORMAT_R8_UNORM";
    case VK_FORMAT_R8_SRGB: return "VK_FORMAT_R8_SRGB";
    case VK_FORMAT_R8G8_UNORM: return "VK_FORMAT_R8G8_UNORM";
    case VK_FORMAT_R8G8_SRGB: return "VK_FORMAT_R8G8_SRGB";
    case VK_FORMAT_R8G8B8_UNORM: return "VK_FORMAT_R8G8B8_UNORM";
    case VK_FORMAT_R8G8B8_SRGB: return "VK_FORMAT_R8G8B8_SRGB";
    case VK_FORMAT_R8G8B8A8_UNORM: return "VK_FORMAT_R8G8B8A8_UNORM";
    case VK_FORMAT_R8G8B8A8_SRGB: return "VK_FORMAT_R8G8B8A8_SRGB";
    case VK_FORMAT_B8G8R8A8_UNORM: return "VK_FORMAT_B8G8R8A8_UNORM";
    case VK_FORMAT_B8G8R8A8_SRGB: return "VK_FORMAT_B8G8R8A8_SRGB";
    case VK_FORMAT_R16_UNORM: return "VK_FORMAT_R16_UNORM";
    case VK_FORMAT_R16_SFLOAT: return "VK_FORMAT_R16_SFLOAT";
    case VK_FORMAT_R16G16_UNORM: return "VK_FORMAT_R16G16_UNORM";
    case VK_FORMAT_R16G16_SFLOAT: return "VK_FORMAT_R16G16_SFLOAT";
    case VK_FORMAT_R16G16B16A16_UNORM: return "VK_FORMAT_R16G16B16A16_UNORM";
    case VK_FORMAT_R16G16B16A16_SFLOAT: return "VK_FORMAT_R16G16B16A16_SFLOAT";
    case VK_FORMAT_R32_SFLOAT: return "VK_FORMAT_R32_SFLOAT";
    case VK_FORMAT_R32G32B32A32_SFLOAT: return "VK_FORMAT_R32G32B32A32_SFLOAT";
    default: return "VkFormat " + std::to_string(int(format));
  }
}

bool isSrgb(VkFormat format) {
  if (format >= VK_FORMAT_ASTC_4x4_UNORM_BLOCK && format <= VK_FORMAT_ASTC_12x12_SRGB_BLOCK)
    return (format - VK_FORMAT_ASTC_4x4_UNORM_BLOCK) % 2 == 1;  // UNORM and SRGB alternate
  switch (format) {
    case VK_FORMAT_R8_SRGB:
    case VK_FORMAT_R8G8_SRGB:
    case VK_FORMAT_R8G8B8_SRGB:
    case VK_FORMAT_B8G8R8_SRGB:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_A8B8G8R8_SRGB_PACK32:
    case VK_FORMAT_BC1_RGB_SRGB_BLOCK:
    case VK_FORMAT_BC1_RGBA_SRGB_BLOCK:
    case VK_FORMAT_BC2_SRGB_BLOCK:
    case VK_FORMAT_BC3_SRGB_BLOCK:
    case VK_FORMAT_BC7_SRGB_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8_SRGB_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8A1_SRGB_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8A8_SRGB_BLOCK: return true;
    default: return false;
  }
}

// The channels of a format glint reads a roughness map from, 0 for any other: the UNORM and float
// colour formats, which the shader's float sampler reads as they are (not the integer formats, which it
// cannot read, nor SNORM, nor depth or stencil, nor A8, whose one channel is alpha), the ones sRGB
// decoding would not bend (checkEngineImage refuses sRGB with its own message). Whether the device can
// sample one is checkSampleable's question.
uint32_t roughnessChannels(VkFormat format) {
  if (format >= VK_FORMAT_ASTC_4x4_UNORM_BLOCK && format <= VK_FORMAT_ASTC_12x12_SRGB_BLOCK)
    return isSrgb(format) ? 0 : 4;
  if (format >= VK_FORMAT_ASTC_4x4_SFLOAT_BLOCK && format <= VK_FORMAT_ASTC_12x12_SFLOAT_BLOCK) return 4;
  switch (format) {
    case VK_FORMAT_R8_UNORM:
    case VK_FORMAT_R16_UNORM:
    case VK_FORMAT_R16_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_BC4_UNORM_BLOCK:
    case VK_FORMAT_EAC_R11_UNORM_BLOCK: return 1;
    case VK_FORMAT_R4G4_UNORM_PACK8:
    case VK_FORMAT_R8G8_UNORM:
    case VK_FORMAT_R16G16_UNORM:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_BC5_UNORM_BLOCK:
    case VK_FORMAT_EAC_R11G11_UNORM_BLOCK: return 2;
    case VK_FORMAT_R5G6B5_UNORM_PACK16:
    case VK_FORMAT_B5G6R5_UNORM_PACK16:
    case VK_FORMAT_R8G8B8_UNORM:
    case VK_FORMAT_B8G8R8_UNORM:
    case VK_FORMAT_R16G16B16_UNORM:
    case VK_FORMAT_R16G16B16_SFLOAT:
    case VK_FORMAT_R32G32B32_SFLOAT:
    case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
    case VK_FORMAT_E5B9G9R9_UFLOAT_PACK32:
    case VK_FORMAT_BC1_RGB_UNORM_BLOCK:
    case VK_FORMAT_BC6H_UFLOAT_BLOCK:
    case VK_FORMAT_BC6H_SFLOAT_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8_UNORM_BLOCK: return 3;
    case VK_FORMAT_R4G4B4A4_UNORM_PACK16:
    case VK_FORMAT_B4G4R4A4_UNORM_PACK16:
    case VK_FORMAT_A4R4G4B4_UNORM_PACK16:
    case VK_FORMAT_A4B4G4R4_UNORM_PACK16:
    case VK_FORMAT_R5G5B5A1_UNORM_PACK16:
    case VK_FORMAT_B5G5R5A1_UNORM_PACK16:
    case VK_FORMAT_A1R5G5B5_UNORM_PACK16:
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_A8B8G8R8_UNORM_PACK32:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
    case VK_FORMAT_A2R10G10B10_UNORM_PACK32:
    case VK_FORMAT_R16G16B16A16_UNORM:
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_BC1_RGBA_UNORM_BLOCK:
    case VK_FORMAT_BC2_UNORM_BLOCK:
    case VK_FORMAT_BC3_UNORM_BLOCK:
    case VK_FORMAT_BC7_UNORM_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8A1_UNORM_BLOCK:
    case VK_FORMAT_ETC2_R8G8B8A8_UNORM_BLOCK: return 4;
    default: return 0;
  }
}

// The formats an engine image holding `encoding` may have; the first is the one host texels go into.
std::vector<VkFormat> formatsFor(NormalEncoding encoding) {
  switch (encoding) {
    case NormalEncoding::rgba8Unorm: return {VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_UNORM};
    case NormalEncoding::rgb8Unorm: return {VK_FORMAT_R8G8B8_UNORM};
    case NormalEncoding::rg8Unorm: return {VK_FORMAT_R8G8_UNORM};
    case NormalEncoding::rg16Unorm: return {VK_FORMAT_R16G16_UNORM};
    case NormalEncoding::rgba16Unorm: return {VK_FORMAT_R16G16B16A16_UNORM};
    case NormalEncoding::rgba16Float: return {VK_FORMAT_R16G16B16A16_SFLOAT};
    case NormalEncoding::rgba32Float: return {VK_FORMAT_R32G32B32A32_SFLOAT};
  }
  return {};
}

// Host texels of rgb8 are widened to RGBA8 on upload: few devices sample R8G8B8.
VkFormat hostFormat(NormalEncoding encoding) {
  return encoding == NormalEncoding::rgb8Unorm ? VK_FORMAT_R8G8B8A8_UNORM : formatsFor(encoding).front();
}

// The single pass reads host RGBA8 (and widened RGB8) texels four at a time, from an RGBA32UI image a
// quarter as wide (toksvig_mips_single_pass.glsl says why); not with a roughness map, which that shader
// variant does not read.
constexpr VkFormat kPackedFormat = VK_FORMAT_R32G32B32A32_UINT;
bool readsPacked(const ToksvigMipGeneratorDesc& desc) {
  const NormalEncoding encoding = desc.decoding.encoding;
  return desc.path == MipPath::singlePass && desc.source == MipSource::host &&
         (encoding == NormalEncoding::rgba8Unorm || encoding == NormalEncoding::rgb8Unorm) &&
         (desc.roughness == RoughnessSource::none || desc.roughness == RoughnessSource::constant);
}
uint32_t packedWidth(uint32_t width) { return (width + 3) / 4; }

uint32_t decodeMode(NormalEncoding encoding) {
  if (isTwoChannel(encoding)) return gpu::kToksvigDecodeUnormXy;
  if (encoding == NormalEncoding::rgba16Float || encoding == NormalEncoding::rgba32Float)
    return gpu::kToksvigDecodeFloatXyz;
  return gpu::kToksvigDecodeUnormXyz;
}

uint32_t virtualSize(uint32_t size, uint32_t level) { return (size + (1u << level) - 1u) >> level; }

// vec4 slots of the single pass's scratch buffer after its 16-byte header: the tiles' level-6 sums, the
// level-7 sums (levels 8 and up reuse these two regions in turn), and the edge lists of levels 1..6
// (toksvig_mips_single_pass.glsl).
VkDeviceSize singlePassScratchBytes(uint32_t width, uint32_t height, uint32_t levels) {
  constexpr uint32_t kAbove = gpu::kToksvigMipTileLevels + 1;
  VkDeviceSize slots = VkDeviceSize(virtualSize(width, gpu::kToksvigMipTileLevels)) *
                       virtualSize(height, gpu::kToksvigMipTileLevels);
  if (levels > kAbove) slots += VkDeviceSize(reference::mipSize(width, kAbove)) * reference::mipSize(height, kAbove);
  for (uint32_t level = 1; level <= gpu::kToksvigMipTileLevels; ++level)
    slots += 2 * (VkDeviceSize(virtualSize(width, level)) + virtualSize(height, level));
  return 16 + slots * 16;
}

Status invalid(const std::string& message) { return Status::error(ErrorCode::invalidArgument, message); }

std::string sizeText(uint32_t width, uint32_t height) { return std::to_string(width) + " x " + std::to_string(height); }

bool canSample(const detail::ContextState& context, VkFormat format) {
  VkFormatProperties properties{};
  context.vk.vkGetPhysicalDeviceFormatProperties(context.physicalDevice, format, &properties);
  return (properties.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT) != 0;
}

Status checkEngineImage(const EngineImage& image, const std::string& field, uint32_t width, uint32_t height) {
  if (image.image == VK_NULL_HANDLE) return invalid(field + ".image is VK_NULL_HANDLE");
  if ((image.usage & VK_IMAGE_USAGE_SAMPLED_BIT) == 0)
    return invalid(field + ".usage = 0x" + [&] {
      char hex[16];
      std::snprintf(hex, sizeof hex, "%x", image.usage);
      return std::string(hex);
    }() + ": lacks VK_IMAGE_USAGE_SAMPLED_BIT (glint samples it)");
  if (image.width != width || image.height != height)
    return invalid(field + " is " + sizeText(image.width, image.height) + ", the map is " + sizeText(width, height) +
                   " (" + kDesc + ".width, .height)");
  if (isSrgb(image.format))
    return Status::error(ErrorCode::unsupportedFormat,
                         field + ".format = " + formatName(image.format) +
                             ": sRGB decoding would bend the values; create the image (or a view) as UNORM");
  return {};
}

Status checkSampleable(const detail::ContextState& context, VkFormat format, const std::string& field) {
  if (!canSample(context, format))
    return Status::error(ErrorCode::unsupportedFormat,
                         field + " = " + formatName(format) + ": this device cannot sample it (optimal tiling)");
  return {};
}

Status validate(const detail::ContextState& context, const ToksvigMipGeneratorDesc& desc) {
  const std::string d = kDesc;
  const uint32_t maxSize = context.properties.limits.maxImageDimension2D;
  if (desc.width == 0 || desc.height == 0)
    return invalid(d + ": size " + sizeText(desc.width, desc.height) + ": width and height must be at least 1");
  if (desc.width > maxSize || desc.height > maxSize)
    return invalid(d + ": size " + sizeText(desc.width, desc.height) + " exceeds the device's maxImageDimension2D (" +
                   std::to_string(maxSize) + ")");
  if (reference::mipLevelCount(desc.width, desc.height) > gpu::kToksvigMipMaxLevels)
    return invalid(d + ": size " + sizeText(desc.width, desc.height) + " needs more than " +
                   std::to_string(gpu::kToksvigMipMaxLevels) + " levels");
  const NormalEncoding encoding = desc.decoding.encoding;
  if (bytesPerTexel(encoding) == 0)
    return invalid(d + ".decoding.encoding = " + std::to_string(uint32_t(encoding)) + ": not a NormalEncoding");
  if (desc.decoding.green != GreenConvention::openGL && desc.decoding.green != GreenConvention::directX)
    return invalid(d + ".decoding.green = " + std::to_string(uint32_t(desc.decoding.green)) + ": not a GreenConvention");

  if (desc.source == MipSource::engineImage) {
    if (Status s = checkEngineImage(desc.sourceImage, d + ".sourceImage", desc.width, desc.height); !s) return s;
    bool matches = false;
    std::string accepted;
    for (VkFormat format : formatsFor(encoding)) {
      matches |= format == desc.sourceImage.format;
      accepted += (accepted.empty() ? "" : " or ") + formatName(format);
    }
    if (!matches)
      return Status::error(ErrorCode::unsupportedFormat, d + ".sourceImage.format = " +
                                                             formatName(desc.sourceImage.format) + " does not hold " +
                                                             toString(encoding) + " (" + accepted + ")");
    if (Status s = checkSampleable(context, desc.sourceImage.format, d + ".sourceImage.format"); !s) return s;
  } else if (desc.source == MipSource::host) {
    if (Status s = checkSampleable(context, readsPacked(desc) ? kPackedFormat : hostFormat(encoding),
                                   d + ".decoding.encoding " + toString(encoding) +
                                                                      " needs");
        !s)
      return s;
  } else {
    return invalid(d + ".source = " + std::to_string(uint32_t(desc.source)) + ": not a MipSource");
  }

  if (!std::isfinite(desc.exponent) || desc.exponent < 0.0f || desc.exponent > kLargestHalf)
    return invalid(d + ".exponent = " + std::to_string(desc.exponent) +
                   ": must be 0 (no factor chain) or a Blinn-Phong exponent up to 65504");

  switch (desc.roughness) {
    case RoughnessSource::none: break;
    case RoughnessSource::constant:
      if (!(desc.baseAlpha >= 0.0f && desc.baseAlpha <= 1.0f))
        return invalid(d + ".baseAlpha = " + std::to_string(desc.baseAlpha) + ": a GGX alpha is in [0, 1]");
      break;
    case RoughnessSource::host:
      if (Status s = checkSampleable(context, VK_FORMAT_R32_SFLOAT, d + ".roughness host needs"); !s) return s;
      break;
    case RoughnessSource::engineImage: {
      const EngineImage& image = desc.roughnessImage;
      if (Status s = checkEngineImage(image, d + ".roughnessImage", desc.width, desc.height); !s) return s;
      const uint32_t channels = roughnessChannels(image.format);
      if (channels == 0)
        return Status::error(ErrorCode::unsupportedFormat,
                             d + ".roughnessImage.format = " + formatName(image.format) +
                                 ": not a format glint reads roughness from (UNORM or float colour formats, "
                                 "BC, ETC2, EAC and ASTC among them; not integer, SNORM, depth or stencil)");
      if (Status s = checkSampleable(context, image.format, d + ".roughnessImage.format"); !s) return s;
      if (desc.roughnessChannel >= channels)
        return invalid(d + ".roughnessChannel = " + std::to_string(desc.roughnessChannel) + ": " +
                       formatName(image.format) + " has " + std::to_string(channels) + " channel(s)");
      break;
    }
    default: return invalid(d + ".roughness = " + std::to_string(uint32_t(desc.roughness)) + ": not a RoughnessSource");
  }
  if (desc.roughness != RoughnessSource::none && desc.roughnessUnit != RoughnessUnit::perceptual &&
      desc.roughnessUnit != RoughnessUnit::alpha)
    return invalid(d + ".roughnessUnit = " + std::to_string(uint32_t(desc.roughnessUnit)) + ": not a RoughnessUnit");

  if (desc.singlePassBlockSide != 0 && desc.singlePassBlockSide != 4 && desc.singlePassBlockSide != 8 &&
      desc.singlePassBlockSide != 16)
    return invalid(d + ".singlePassBlockSide = " + std::to_string(desc.singlePassBlockSide) + ": 0, 4, 8 or 16");
  if (desc.path != MipPath::singlePass && desc.path != MipPath::perLevel)
    return invalid(d + ".path = " + std::to_string(uint32_t(desc.path)) + ": not a MipPath");
  const uint32_t storageImages = desc.path == MipPath::singlePass ? 3 * gpu::kToksvigMipMaxLevels : 5;
  if (context.properties.limits.maxPerStageDescriptorStorageImages < storageImages)
    return Status::error(ErrorCode::missingFeature,
                         d + ".path: needs " + std::to_string(storageImages) +
                             " storage images per stage, the device allows " +
                             std::to_string(context.properties.limits.maxPerStageDescriptorStorageImages) +
                             (desc.path == MipPath::singlePass ? " (MipPath::perLevel needs 5)" : ""));
  return {};
}

bool sameSubresource(const EngineImage& a, const EngineImage& b) {
  return a.image == b.image && a.mipLevel == b.mipLevel && a.arrayLayer == b.arrayLayer;
}

// An image glint writes and overwrites whole each record: its old contents are discarded (UNDEFINED),
// after whatever last touched it.
ImageState discarding(const ImageState& last) { return {VK_IMAGE_LAYOUT_UNDEFINED, last.stages, last.access}; }

}  // namespace

struct ToksvigMipGenerator::State {
  const detail::ContextState* context = nullptr;
  ToksvigMipGeneratorDesc desc;
  uint32_t levels = 0;
  uint32_t blockSide = 4;  // single pass: base texels an invocation reduces alone, a side
  gpu::ToksvigMipConstants constants{};
  VkSampler sampler = VK_NULL_HANDLE;

  // The source and roughness maps: views of the engine's images (owned here), or upload images.
  VkImageView engineSourceView = VK_NULL_HANDLE;
  VkImageView engineRoughnessView = VK_NULL_HANDLE;
  bool roughnessIsSource = false;  // one engine image holds both (e.g. normal xy in RG, roughness in B)
  bool packed = false;             // readsPacked(desc): hostSource is RGBA32UI, four texels in each
  detail::GpuImage hostSource;
  detail::GpuBuffer hostSourceStaging;
  ImageState hostSourceState;
  bool hostSourceUploaded = false;
  detail::GpuImage hostRoughness;
  detail::GpuBuffer hostRoughnessStaging;
  ImageState hostRoughnessState;
  bool hostRoughnessUploaded = false;

  // Outputs; the chains not asked for are 1 x 1 stand-ins, so every binding is filled.
  detail::GpuImage normals, factor, alpha;
  MipChainImage normalsOut, factorOut, alphaOut;
  std::vector<VkImageView> normalViews, factorViews, alphaViews;  // one per level
  ImageState outputState;
  ImageState standInState;  // stand-ins stay in GENERAL

  // perLevel: fp32 averages of levels 1.. (image level k holds chain level k + 1).
  detail::GpuImage averages;
  std::vector<VkImageView> averageViews;
  ImageState averagesState;
  // singlePass: counter, tile sums and edge lists.
  detail::GpuBuffer scratch;

  detail::ComputePipeline pipeline;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> sets;  // singlePass: one; perLevel: one per level

  ~State();
  Status create();
  Status createOutputs();
  Status createPipeline();
  Status writeDescriptors();
  VkImageView sourceView() const { return engineSourceView != VK_NULL_HANDLE ? engineSourceView : hostSource.view; }
  VkImageView roughnessView() const {
    if (desc.roughness == RoughnessSource::host) return hostRoughness.view;
    if (desc.roughness == RoughnessSource::engineImage && !roughnessIsSource) return engineRoughnessView;
    return sourceView();
  }
  Result<detail::GpuImage> createChain(VkFormat format, uint32_t width, uint32_t height, uint32_t mipLevels,
                                       VkImageUsageFlags usage, const char* name, std::vector<VkImageView>* views);
  Result<VkImageView> createEngineView(const EngineImage& image, const char* name);
  void recordUploads(VkCommandBuffer cmd, const ToksvigMipRecordDesc& record, std::vector<VkImageMemoryBarrier2>& before);
  void recordSinglePass(VkCommandBuffer cmd);
  void recordPerLevel(VkCommandBuffer cmd);
};

ToksvigMipGenerator::State::~State() {
  if (context == nullptr) return;
  const detail::VulkanFunctions& vk = context->vk;
  const VkDevice device = context->device;
  if (pool != VK_NULL_HANDLE) vk.vkDestroyDescriptorPool(device, pool, context->allocator);
  detail::destroy(*context, pipeline);
  for (auto* views : {&normalViews, &factorViews, &alphaViews, &averageViews})
    for (VkImageView view : *views) vk.vkDestroyImageView(device, view, context->allocator);
  for (detail::GpuImage* image : {&normals, &factor, &alpha, &averages, &hostSource, &hostRoughness})
    detail::destroy(*context, *image);
  for (detail::GpuBuffer* buffer : {&scratch, &hostSourceStaging, &hostRoughnessStaging}) detail::destroy(*context, *buffer);
  if (engineSourceView != VK_NULL_HANDLE) vk.vkDestroyImageView(device, engineSourceView, context->allocator);
  if (engineRoughnessView != VK_NULL_HANDLE) vk.vkDestroyImageView(device, engineRoughnessView, context->allocator);
  if (sampler != VK_NULL_HANDLE) vk.vkDestroySampler(device, sampler, context->allocator);
}

Result<detail::GpuImage> ToksvigMipGenerator::State::createChain(VkFormat format, uint32_t width, uint32_t height,
                                                                  uint32_t mipLevels, VkImageUsageFlags usage,
                                                                  const char* name, std::vector<VkImageView>* views) {
  detail::ImageDesc imageDesc;
  imageDesc.format = format;
  imageDesc.width = width;
  imageDesc.height = height;
  imageDesc.mipLevels = mipLevels;
  imageDesc.usage = usage;
  imageDesc.name = name;
  Result<detail::GpuImage> image = detail::createImage(*context, imageDesc);
  if (!image || views == nullptr) return image;
  for (uint32_t level = 0; level < mipLevels; ++level) {
    Result<VkImageView> view = detail::createMipView(*context, image.value(), level);
    if (!view) {
      detail::destroy(*context, image.value());
      return view.status();
    }
    views->push_back(view.value());
  }
  return image;
}

Result<VkImageView> ToksvigMipGenerator::State::createEngineView(const EngineImage& image, const char* name) {
  VkImageViewCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  info.image = image.image;
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = image.format;
  info.subresourceRange = detail::colorRange(image.mipLevel, 1, image.arrayLayer, 1);
  VkImageView view = VK_NULL_HANDLE;
  const VkResult result = context->vk.vkCreateImageView(context->device, &info, context->allocator, &view);
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkCreateImageView(") + name + ")");
  return view;
}

Status ToksvigMipGenerator::State::createOutputs() {
  const VkImageUsageFlags outputUsage =
      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  const uint32_t w = desc.width, h = desc.height;
  struct Output {
    detail::GpuImage* image;
    MipChainImage* out;
    std::vector<VkImageView>* views;
    VkFormat format;
    bool wanted;
    const char* name;
  };
  const Output outputs[] = {
      {&normals, &normalsOut, &normalViews, kNormalsFormat, true, "Toksvig normal mips"},
      {&factor, &factorOut, &factorViews, kFactorFormat, desc.exponent > 0.0f, "Toksvig factor mips"},
      {&alpha, &alphaOut, &alphaViews, kAlphaFormat, desc.roughness != RoughnessSource::none, "GGX alpha mips"},
  };
  for (const Output& output : outputs) {
    Result<detail::GpuImage> image =
        output.wanted ? createChain(output.format, w, h, levels, outputUsage, output.name, output.views)
                      : createChain(output.format, 1, 1, 1, VK_IMAGE_USAGE_STORAGE_BIT, output.name, output.views);
    if (!image) return image.status();
    *output.image = image.value();
    if (output.wanted) *output.out = {image->image, image->view, output.format, w, h, levels};
  }

  if (desc.source == MipSource::host) {
    Result<detail::GpuImage> image =
        packed ? createChain(kPackedFormat, packedWidth(w), h, 1, VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                             "normal map upload (4 texels a texel)", nullptr)
               : createChain(hostFormat(desc.decoding.encoding), w, h, 1,
                             VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "normal map upload", nullptr);
    if (!image) return image.status();
    hostSource = image.value();
    const uint32_t texelBytes = packed ? 16 : detail::bytesPerTexel(hostSource.format);
    Result<detail::GpuBuffer> staging =
        detail::createBuffer(*context, VkDeviceSize(hostSource.width) * h * texelBytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                             detail::MemoryUse::hostVisible, "normal map staging");
    if (!staging) return staging.status();
    hostSourceStaging = staging.value();
  } else {
    Result<VkImageView> view = createEngineView(desc.sourceImage, "normal map source");
    if (!view) return view.status();
    engineSourceView = view.value();
  }
  if (desc.roughness == RoughnessSource::host) {
    Result<detail::GpuImage> image = createChain(VK_FORMAT_R32_SFLOAT, w, h, 1,
                                                 VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                                                 "roughness upload", nullptr);
    if (!image) return image.status();
    hostRoughness = image.value();
    Result<detail::GpuBuffer> staging =
        detail::createBuffer(*context, VkDeviceSize(w) * h * sizeof(float), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                             detail::MemoryUse::hostVisible, "roughness staging");
    if (!staging) return staging.status();
    hostRoughnessStaging = staging.value();
  } else if (desc.roughness == RoughnessSource::engineImage) {
    roughnessIsSource = desc.source == MipSource::engineImage && sameSubresource(desc.roughnessImage, desc.sourceImage);
    if (!roughnessIsSource) {
      Result<VkImageView> view = createEngineView(desc.roughnessImage, "roughness source");
      if (!view) return view.status();
      engineRoughnessView = view.value();
    }
  }

  if (desc.path == MipPath::perLevel) {
    // At least one level, so that every descriptor set has an image to bind even for a 1 x 1 map.
    Result<detail::GpuImage> image =
        createChain(kAveragesFormat, reference::mipSize(w, 1), reference::mipSize(h, 1), levels > 1 ? levels - 1 : 1,
                    VK_IMAGE_USAGE_STORAGE_BIT, "Toksvig fp32 averages", &averageViews);
    if (!image) return image.status();
    averages = image.value();
  } else {
    Result<detail::GpuBuffer> buffer =
        detail::createBuffer(*context, singlePassScratchBytes(w, h, levels),
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             detail::MemoryUse::deviceLocal, "Toksvig single-pass scratch");
    if (!buffer) return buffer.status();
    scratch = buffer.value();
  }

  VkSamplerCreateInfo samplerInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  samplerInfo.magFilter = VK_FILTER_NEAREST;
  samplerInfo.minFilter = VK_FILTER_NEAREST;
  samplerInfo.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  samplerInfo.addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  const VkResult result = detail::nullOnFailure(
      context->vk.vkCreateSampler(context->device, &samplerInfo, context->allocator, &sampler), sampler);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateSampler(Toksvig mip source)");
  return {};
}

namespace {

std::vector<VkDescriptorSetLayoutBinding> bindingsFor(MipPath path) {
  using detail::computeBinding;
  const uint32_t count = path == MipPath::singlePass ? gpu::kToksvigMipMaxLevels : 1;
  std::vector<VkDescriptorSetLayoutBinding> bindings = {
      computeBinding(kBindingSource, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER),
      computeBinding(kBindingRoughness, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER),
      computeBinding(kBindingNormals, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, count),
      computeBinding(kBindingFactor, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, count),
      computeBinding(kBindingAlpha, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, count),
  };
  if (path == MipPath::singlePass) {
    bindings.push_back(computeBinding(kBindingScratch, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER));
  } else {
    bindings.push_back(computeBinding(kBindingAveragesBelow, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE));
    bindings.push_back(computeBinding(kBindingAverages, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE));
  }
  return bindings;
}

struct Specialization {
  uint32_t decode;
  uint32_t roughness;
  VkBool32 writeFactor;
  uint32_t blocks;  // single pass: 4 x 4 blocks an invocation reduces, a side
  uint32_t side;    // single pass: invocations a side of the workgroup
  uint32_t levelCount;
  VkBool32 tileEdges;
  VkBool32 allTilesInterior;  // both sides multiples of the tile size (toksvig_mips_single_pass.glsl)
};

// Whether a tile level's last column or row takes a virtual texel from beyond its tile
// (toksvig_mips_single_pass.glsl): a virtual grid one wider or taller than the level.
bool hasTileEdges(uint32_t width, uint32_t height, uint32_t levels) {
  for (uint32_t level = 1; level <= gpu::kToksvigMipTileLevels && level < levels; ++level)
    if (virtualSize(width, level) > reference::mipSize(width, level) ||
        virtualSize(height, level) > reference::mipSize(height, level))
      return true;
  return false;
}

}  // namespace

Status ToksvigMipGenerator::State::createPipeline() {
  const std::vector<VkDescriptorSetLayoutBinding> bindings = bindingsFor(desc.path);
  Specialization specialization{};
  specialization.decode = decodeMode(desc.decoding.encoding);
  specialization.roughness = desc.roughness == RoughnessSource::none       ? gpu::kToksvigRoughnessNone
                             : desc.roughness == RoughnessSource::constant ? gpu::kToksvigRoughnessConstant
                                                                           : gpu::kToksvigRoughnessMap;
  specialization.writeFactor = desc.exponent > 0.0f;
  specialization.blocks = blockSide / 4;
  specialization.side = gpu::kToksvigMipTileSize / blockSide;
  specialization.levelCount = levels;
  specialization.tileEdges = hasTileEdges(desc.width, desc.height, levels);
  // Both sides multiples of the tile; the other two terms always hold then, and are what the shader's
  // isWholeTexel takes for granted: no tile edges, and every tile level exists.
  specialization.allTilesInterior = desc.width % gpu::kToksvigMipTileSize == 0 &&
                                    desc.height % gpu::kToksvigMipTileSize == 0 && !specialization.tileEdges &&
                                    levels > gpu::kToksvigMipTileLevels;
  const VkSpecializationMapEntry entries[] = {
      {0, offsetof(Specialization, decode), sizeof(uint32_t)},
      {1, offsetof(Specialization, roughness), sizeof(uint32_t)},
      {2, offsetof(Specialization, writeFactor), sizeof(VkBool32)},
      {3, offsetof(Specialization, blocks), sizeof(uint32_t)},
      {4, offsetof(Specialization, side), sizeof(uint32_t)},
      {5, offsetof(Specialization, levelCount), sizeof(uint32_t)},
      {6, offsetof(Specialization, tileEdges), sizeof(VkBool32)},
      {7, offsetof(Specialization, allTilesInterior), sizeof(VkBool32)},
  };
  detail::ComputePipelineDesc pipelineDesc;
  pipelineDesc.name = desc.path == MipPath::singlePass ? "Toksvig mips (single pass)" : "Toksvig mips (per level)";
  // The single pass comes in normals-only builds without the factor and alpha stores, with and without
  // the tile-edge code: lavapipe pays at create time for code behind a false specialization constant too.
  using Spirv = std::span<const uint32_t>;
  // [packed][every output, normals only, normals only without tile edges]
  const Spirv singlePassBuilds[2][3] = {
      {spirv::toksvig_mips_single_pass_comp, spirv::toksvig_mips_single_pass_normals_comp,
       spirv::toksvig_mips_single_pass_normals_no_edges_comp},
      {spirv::toksvig_mips_single_pass_packed_comp, spirv::toksvig_mips_single_pass_packed_normals_comp,
       spirv::toksvig_mips_single_pass_packed_normals_no_edges_comp}};
  const bool normalsOnly = !specialization.writeFactor && specialization.roughness == gpu::kToksvigRoughnessNone;
  const uint32_t build = !normalsOnly ? 0 : specialization.tileEdges != VK_FALSE ? 1 : 2;
  pipelineDesc.spirv = desc.path == MipPath::singlePass ? singlePassBuilds[packed ? 1 : 0][build]
                                                        : Spirv(spirv::toksvig_mips_per_level_comp);
  pipelineDesc.bindings = bindings;
  pipelineDesc.pushConstantSize = sizeof(gpu::ToksvigMipConstants);
  pipelineDesc.specializationEntries = desc.path == MipPath::singlePass ? std::span(entries) : std::span(entries).first(3);
  pipelineDesc.specializationData = &specialization;
  pipelineDesc.specializationSize = sizeof specialization;
  Result<detail::ComputePipeline> created = detail::createComputePipeline(*context, pipelineDesc);
  if (!created) return created.status();
  pipeline = created.value();

  const uint32_t setCount = desc.path == MipPath::singlePass ? 1 : levels;
  Result<VkDescriptorPool> createdPool = detail::createDescriptorPool(*context, bindings, setCount, pipelineDesc.name);
  if (!createdPool) return createdPool.status();
  pool = createdPool.value();
  for (uint32_t i = 0; i < setCount; ++i) {
    Result<VkDescriptorSet> set = detail::allocateDescriptorSet(*context, pool, pipeline.setLayout, pipelineDesc.name);
    if (!set) return set.status();
    sets.push_back(set.value());
  }
  return {};
}

Status ToksvigMipGenerator::State::writeDescriptors() {
  // A view of `level` of a chain; the stand-ins (and the unused tail of the single pass's arrays) bind
  // their last view: never written, since the shader writes only levels that exist and chains asked for.
  auto viewOf = [](const std::vector<VkImageView>& views, uint32_t level) {
    return views[level < views.size() ? level : views.size() - 1];
  };
  for (uint32_t s = 0; s < sets.size(); ++s) {
    detail::DescriptorWriter writer(sets[s]);
    writer.sampledImage(kBindingSource, sourceView(), sampler);
    writer.sampledImage(kBindingRoughness, roughnessView(), sampler);
    if (desc.path == MipPath::singlePass) {
      for (uint32_t level = 0; level < gpu::kToksvigMipMaxLevels; ++level) {
        writer.storageImage(kBindingNormals, viewOf(normalViews, level), level);
        writer.storageImage(kBindingFactor, viewOf(factorViews, level), level);
        writer.storageImage(kBindingAlpha, viewOf(alphaViews, level), level);
      }
      writer.storageBuffer(kBindingScratch, scratch.buffer);
    } else {
      // Set s writes level s; it reads the averages of level s - 1 (held at image level s - 2).
      writer.storageImage(kBindingNormals, viewOf(normalViews, s));
      writer.storageImage(kBindingFactor, viewOf(factorViews, s));
      writer.storageImage(kBindingAlpha, viewOf(alphaViews, s));
      writer.storageImage(kBindingAveragesBelow, viewOf(averageViews, s >= 2 ? s - 2 : 0));
      writer.storageImage(kBindingAverages, viewOf(averageViews, s >= 1 ? s - 1 : 0));
    }
    writer.update(*context);
  }
  return {};
}

Status ToksvigMipGenerator::State::create() {
  levels = reference::mipLevelCount(desc.width, desc.height);
  packed = readsPacked(desc);
  blockSide = desc.singlePassBlockSide != 0 ? desc.singlePassBlockSide
              : context->properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? 8 : 4;
  constants.width = desc.width;
  constants.height = desc.height;
  constants.levelCount = levels;
  constants.tilesX = virtualSize(desc.width, gpu::kToksvigMipTileLevels);
  constants.tilesY = virtualSize(desc.height, gpu::kToksvigMipTileLevels);
  constants.roughnessChannel = desc.roughness == RoughnessSource::engineImage ? desc.roughnessChannel : 0;
  constants.exponent = desc.exponent;
  constants.baseAlpha = desc.baseAlpha;
  constants.greenSign = desc.decoding.green == GreenConvention::directX ? -1.0f : 1.0f;
  constants.renormalize = desc.decoding.renormalize ? 1 : 0;
  constants.roughnessIsPerceptual = desc.roughnessUnit == RoughnessUnit::perceptual ? 1 : 0;
  if (Status s = createOutputs(); !s) return s;
  if (Status s = createPipeline(); !s) return s;
  return writeDescriptors();
}

Result<ToksvigMipGenerator> ToksvigMipGenerator::create(Context& context, const ToksvigMipGeneratorDesc& desc) {
  const detail::ContextState& c = context.state();
  if (Status s = validate(c, desc); !s) return s;
  auto state = std::make_unique<State>();
  state->context = &c;
  state->desc = desc;
  if (Status s = state->create(); !s) return s;  // the State's destructor frees what was made
  return ToksvigMipGenerator(std::move(state));
}

namespace {

// An engine image's hand-over around a record (`field` + "Before" / "After"): it comes in with its
// contents, and goes back as handBackProblem allows; glint holds it in kSampled between.
Status checkHandOver(const detail::ContextState& context, const ImageState& before, const ImageState& after,
                     const std::string& field, std::string_view image) {
  if (!detail::keepsContents(before.layout))
    return invalid(field + "Before.layout = " + std::to_string(int(before.layout)) + ": " + std::string(image) +
                   " would be discarded (give the layout it is in)");
  if (std::string problem = detail::queueStagesProblem(context, before.stages, field + "Before"); !problem.empty())
    return invalid(problem);
  if (std::string problem = detail::handBackProblem(context, after, kSampled.layout, field + "After", image);
      !problem.empty())
    return invalid(problem);
  return {};
}

Status checkRecord(const detail::ContextState& context, const ToksvigMipGeneratorDesc& desc,
                   const ToksvigMipRecordDesc& record, bool sourceUploaded, bool roughnessUploaded) {
  const std::string r = "ToksvigMipRecordDesc";
  const size_t texels = size_t(desc.width) * desc.height;
  if (desc.source == MipSource::host) {
    const size_t bytes = texels * bytesPerTexel(desc.decoding.encoding);
    if (record.hostPixels.empty() && !sourceUploaded)
      return invalid(r + ".hostPixels is empty and no texels were uploaded before");
    if (!record.hostPixels.empty() && record.hostPixels.size() != bytes)
      return invalid(r + ".hostPixels: " + std::to_string(record.hostPixels.size()) + " bytes, " +
                     sizeText(desc.width, desc.height) + " texels of " + toString(desc.decoding.encoding) + " take " +
                     std::to_string(bytes));
  } else {
    if (Status s = checkHandOver(context, record.sourceBefore, record.sourceAfter, r + ".source", "the normal map"); !s)
      return s;
  }
  if (desc.roughness == RoughnessSource::host) {
    if (record.hostRoughness.empty() && !roughnessUploaded)
      return invalid(r + ".hostRoughness is empty and no roughness was uploaded before");
    if (!record.hostRoughness.empty() && record.hostRoughness.size() != texels)
      return invalid(r + ".hostRoughness: " + std::to_string(record.hostRoughness.size()) + " values for " +
                     sizeText(desc.width, desc.height) + " texels");
  } else if (desc.roughness == RoughnessSource::engineImage &&
             !(desc.source == MipSource::engineImage && sameSubresource(desc.roughnessImage, desc.sourceImage))) {
    if (Status s = checkHandOver(context, record.roughnessBefore, record.roughnessAfter, r + ".roughness",
                                 "the roughness map");
        !s)
      return s;
  }
  // The next record's barrier also waits on these stages before overwriting the outputs.
  if (std::string problem = detail::readerStateProblem(context, record.outputsAfter, r + ".outputsAfter", "the outputs",
                                                       true);
      !problem.empty())
    return invalid(problem);
  return {};
}

void copyBufferToImage(const detail::VulkanFunctions& vk, VkCommandBuffer cmd, const detail::GpuBuffer& buffer,
                       const detail::GpuImage& image) {
  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {image.width, image.height, 1};
  vk.vkCmdCopyBufferToImage(cmd, buffer.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
}

}  // namespace

// Host texels into the staging buffers now, and the copies into the upload images into `cmd`; the
// barriers that make the uploads readable join `before`.
void ToksvigMipGenerator::State::recordUploads(VkCommandBuffer cmd, const ToksvigMipRecordDesc& record,
                                                std::vector<VkImageMemoryBarrier2>& before) {
  const detail::VulkanFunctions& vk = context->vk;
  std::vector<VkImageMemoryBarrier2> toCopy;
  const bool uploadSource = desc.source == MipSource::host && !record.hostPixels.empty();
  const bool uploadRoughness = desc.roughness == RoughnessSource::host && !record.hostRoughness.empty();
  if (uploadSource) {
    std::byte* staging = static_cast<std::byte*>(hostSourceStaging.mapped);
    const std::byte* texels = record.hostPixels.data();
    const size_t width = desc.width, height = desc.height;
    // Rows of the upload image: as many RGBA8 texels as its width holds (packed: 4 a texel, the padding
    // after the last texel of a row zero; the shader never reads it as a normal).
    const size_t rowTexels = packed ? 4 * size_t(hostSource.width) : width;
    if (desc.decoding.encoding == NormalEncoding::rgb8Unorm) {
      for (size_t y = 0; y < height; ++y) {
        std::byte* row = staging + 4 * rowTexels * y;
        for (size_t x = 0; x < width; ++x) {
          std::memcpy(row + 4 * x, texels + 3 * (y * width + x), 3);
          row[4 * x + 3] = std::byte{255};
        }
        std::memset(row + 4 * width, 0, 4 * (rowTexels - width));
      }
    } else if (rowTexels != width) {
      const size_t rowBytes = width * bytesPerTexel(desc.decoding.encoding);
      for (size_t y = 0; y < height; ++y) {
        std::memcpy(staging + 4 * rowTexels * y, texels + rowBytes * y, rowBytes);
        std::memset(staging + 4 * rowTexels * y + rowBytes, 0, 4 * rowTexels - rowBytes);
      }
    } else {
      std::memcpy(staging, texels, record.hostPixels.size());
    }
    toCopy.push_back(detail::imageBarrier(hostSource.image, discarding(hostSourceState), kUploadDestination));
  }
  if (uploadRoughness) {
    std::memcpy(hostRoughnessStaging.mapped, record.hostRoughness.data(), record.hostRoughness.size_bytes());
    toCopy.push_back(detail::imageBarrier(hostRoughness.image, discarding(hostRoughnessState), kUploadDestination));
  }
  detail::pipelineBarrier(vk, cmd, toCopy);
  if (uploadSource) {
    copyBufferToImage(vk, cmd, hostSourceStaging, hostSource);
    before.push_back(detail::imageBarrier(hostSource.image, kUploadDestination, kSampled));
    hostSourceState = kSampled;
    hostSourceUploaded = true;
  }
  if (uploadRoughness) {
    copyBufferToImage(vk, cmd, hostRoughnessStaging, hostRoughness);
    before.push_back(detail::imageBarrier(hostRoughness.image, kUploadDestination, kSampled));
    hostRoughnessState = kSampled;
    hostRoughnessUploaded = true;
  }
}

void ToksvigMipGenerator::State::recordSinglePass(VkCommandBuffer cmd) {
  detail::bindCompute(*context, cmd, pipeline, sets[0]);
  detail::pushConstants(*context, cmd, pipeline, constants);
  context->vk.vkCmdDispatch(cmd, constants.tilesX, constants.tilesY, 1);
}

void ToksvigMipGenerator::State::recordPerLevel(VkCommandBuffer cmd) {
  for (uint32_t level = 0; level < levels; ++level) {
    // Each level reads the fp32 averages the dispatch before wrote.
    if (level > 0) detail::computeToComputeBarrier(context->vk, cmd);
    gpu::ToksvigMipConstants levelConstants = constants;
    levelConstants.level = level;
    detail::bindCompute(*context, cmd, pipeline, sets[level]);
    detail::pushConstants(*context, cmd, pipeline, levelConstants);
    context->vk.vkCmdDispatch(cmd, detail::divideRoundingUp(reference::mipSize(desc.width, level), gpu::kToksvigMipGroupSize),
                              detail::divideRoundingUp(reference::mipSize(desc.height, level), gpu::kToksvigMipGroupSize),
                              1);
  }
}

Status ToksvigMipGenerator::record(VkCommandBuffer cmd, const ToksvigMipRecordDesc& record) {
  State& s = *state_;
  if (cmd == VK_NULL_HANDLE) return invalid("ToksvigMipGenerator::record: cmd is VK_NULL_HANDLE");
  if (Status status = checkRecord(*s.context, s.desc, record, s.hostSourceUploaded, s.hostRoughnessUploaded); !status)
    return status;
  const detail::VulkanFunctions& vk = s.context->vk;

  std::vector<VkImageMemoryBarrier2> before;
  std::vector<VkMemoryBarrier2> memory;
  if (s.desc.path == MipPath::singlePass) {
    // The counter goes back to 0 after the previous record's dispatch is done with the buffer.
    const VkMemoryBarrier2 toFill = detail::memoryBarrier(
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
        VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    detail::pipelineBarrier(vk, cmd, {}, std::span(&toFill, 1));
    vk.vkCmdFillBuffer(cmd, s.scratch.buffer, 0, 16, 0);
    memory.push_back(detail::memoryBarrier(
        VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT));
  } else {
    before.push_back(detail::imageBarrier(s.averages.image, discarding(s.averagesState), kStorageReadWrite));
    s.averagesState = kStorageReadWrite;
  }
  s.recordUploads(cmd, record, before);

  const VkImageSubresourceRange sourceRange =
      detail::colorRange(s.desc.sourceImage.mipLevel, 1, s.desc.sourceImage.arrayLayer, 1);
  const VkImageSubresourceRange roughnessRange =
      detail::colorRange(s.desc.roughnessImage.mipLevel, 1, s.desc.roughnessImage.arrayLayer, 1);
  const bool engineSource = s.desc.source == MipSource::engineImage;
  const bool engineRoughness = s.desc.roughness == RoughnessSource::engineImage && !s.roughnessIsSource;
  if (engineSource) before.push_back(detail::imageBarrier(s.desc.sourceImage.image, record.sourceBefore, kSampled, sourceRange));
  if (engineRoughness)
    before.push_back(detail::imageBarrier(s.desc.roughnessImage.image, record.roughnessBefore, kSampled, roughnessRange));

  // Outputs (and stand-ins) are overwritten whole: discard, after whatever read them last.
  std::vector<VkImageMemoryBarrier2> after;
  const std::pair<const detail::GpuImage*, bool> outputs[] = {{&s.normals, true},
                                                              {&s.factor, s.desc.exponent > 0.0f},
                                                              {&s.alpha, s.desc.roughness != RoughnessSource::none}};
  for (const auto& [image, wanted] : outputs) {
    before.push_back(detail::imageBarrier(image->image, discarding(wanted ? s.outputState : s.standInState), kStorageWrite));
    if (wanted) after.push_back(detail::imageBarrier(image->image, kStorageWrite, record.outputsAfter));
  }
  s.standInState = kStorageWrite;
  detail::pipelineBarrier(vk, cmd, before, memory);

  if (s.desc.path == MipPath::singlePass) {
    s.recordSinglePass(cmd);
  } else {
    s.recordPerLevel(cmd);
  }

  if (engineSource) after.push_back(detail::imageBarrier(s.desc.sourceImage.image, kSampled, record.sourceAfter, sourceRange));
  if (engineRoughness)
    after.push_back(detail::imageBarrier(s.desc.roughnessImage.image, kSampled, record.roughnessAfter, roughnessRange));
  detail::pipelineBarrier(vk, cmd, after);
  s.outputState = record.outputsAfter;
  return {};
}

ToksvigMipGenerator::ToksvigMipGenerator(std::unique_ptr<State> state) : state_(std::move(state)) {}
ToksvigMipGenerator::ToksvigMipGenerator(ToksvigMipGenerator&&) noexcept = default;
ToksvigMipGenerator& ToksvigMipGenerator::operator=(ToksvigMipGenerator&&) noexcept = default;
ToksvigMipGenerator::~ToksvigMipGenerator() = default;

const MipChainImage& ToksvigMipGenerator::normalMips() const { return state_->normalsOut; }
const MipChainImage& ToksvigMipGenerator::toksvigFactorMips() const { return state_->factorOut; }
const MipChainImage& ToksvigMipGenerator::ggxAlphaMips() const { return state_->alphaOut; }
uint32_t ToksvigMipGenerator::levelCount() const { return state_->levels; }
MipPath ToksvigMipGenerator::path() const { return state_->desc.path; }
const ImageState& ToksvigMipGenerator::outputState() const { return state_->outputState; }

}  // namespace glint
