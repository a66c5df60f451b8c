#include <glint/specular_lut.h>

#include <glint_shaders/specular_lut_bake_r16f_comp.spv.h>
#include <glint_shaders/specular_lut_bake_r32f_comp.spv.h>

#include <cmath>
#include <string>
#include <utility>

#include "context_state.h"
#include "pipelines.h"
#include "resources.h"
#include "shader_interface.h"
#include "sync.h"

namespace glint {

static_assert(sizeof(gpu::SpecularLutBakeConstants) == 16, "push constants: the GLSL block is 4 scalars");

struct SpecularLutBaker::State {
  const detail::ContextState* context = nullptr;
  SpecularLutDesc desc;
  detail::ComputePipeline pipeline;
  detail::GpuImage table;
  VkSampler sampler = VK_NULL_HANDLE;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;

  ~State() {
    if (context == nullptr) return;
    const detail::VulkanFunctions& vk = context->vk;
    if (pool != VK_NULL_HANDLE) vk.vkDestroyDescriptorPool(context->device, pool, context->allocator);
    if (sampler != VK_NULL_HANDLE) vk.vkDestroySampler(context->device, sampler, context->allocator);
    detail::destroy(*context, table);
    detail::destroy(*context, pipeline);
  }
};

namespace {

Status invalid(const std::string& message) { return Status::error(ErrorCode::invalidArgument, message); }

std::string formatName(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R16_SFLOAT: return "VK_FORMAT_R16_SFLOAT";
    case VK_FORMAT_R32_SFLOAT: return "VK_FORMAT_R32_SFLOAT";
    default: return std::to_string(int(format));
  }
}

Status validate(const detail::ContextState& context, const SpecularLutDesc& desc) {
  const VkPhysicalDeviceLimits& limits = context.properties.limits;
  if (desc.exponents.empty()) return invalid("SpecularLutDesc.exponents is empty: give at least one exponent");
  for (size_t i = 0; i < desc.exponents.size(); ++i) {
    const float s = desc.exponents[i];
    if (!std::isfinite(s) || !(s > 0.0f))
      return invalid("SpecularLutDesc.exponents[" + std::to_string(i) + "] = " + std::to_string(s) +
                     ": must be finite and > 0");
    if (desc.layout == SpecularLutLayout::warped && s < kSpecularLutWarpedMinExponent)
      return invalid("SpecularLutDesc.exponents[" + std::to_string(i) + "] = " + std::to_string(s) +
                     ": the warped layout takes exponents from 0.001 (below, its cosine axis loses fp32 "
                     "precision); the seed layout takes any exponent > 0");
  }
  if (desc.exponents.size() > limits.maxImageArrayLayers)
    return invalid("SpecularLutDesc.exponents has " + std::to_string(desc.exponents.size()) +
                   " entries: the device allows at most " + std::to_string(limits.maxImageArrayLayers) + " layers");
  if (desc.width < 2 || desc.width > limits.maxImageDimension2D)
    return invalid("SpecularLutDesc.width = " + std::to_string(desc.width) + ": must be 2.." +
                   std::to_string(limits.maxImageDimension2D));
  if (desc.height < 2 || desc.height > limits.maxImageDimension2D)
    return invalid("SpecularLutDesc.height = " + std::to_string(desc.height) + ": must be 2.." +
                   std::to_string(limits.maxImageDimension2D));
  if (desc.format != VK_FORMAT_R16_SFLOAT && desc.format != VK_FORMAT_R32_SFLOAT)
    return invalid("SpecularLutDesc.format = " + formatName(desc.format) +
                   ": must be VK_FORMAT_R16_SFLOAT or VK_FORMAT_R32_SFLOAT");
  if (desc.layout != SpecularLutLayout::seed && desc.layout != SpecularLutLayout::warped)
    return invalid("SpecularLutDesc.layout = " + std::to_string(int(desc.layout)) + ": must be seed or warped");
  if (std::string problem =
          detail::readerStateProblem(context, desc.finalState, "SpecularLutDesc.finalState", "the table", true);
      !problem.empty())
    return invalid(problem);

  VkFormatProperties properties{};
  context.vk.vkGetPhysicalDeviceFormatProperties(context.physicalDevice, desc.format, &properties);
  const VkFormatFeatureFlags needed = VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT |
                                      VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT |
                                      VK_FORMAT_FEATURE_TRANSFER_SRC_BIT;
  if ((properties.optimalTilingFeatures & needed) != needed)
    return Status::error(ErrorCode::unsupportedFormat,
                         "SpecularLutDesc.format = " + formatName(desc.format) +
                             ": the device cannot store, sample with linear filtering and copy it (features " +
                             std::to_string(properties.optimalTilingFeatures) + ")");
  return {};
}

}  // namespace

Result<SpecularLutBaker> SpecularLutBaker::create(Context& context, const SpecularLutDesc& desc) {
  const detail::ContextState& c = context.state();
  if (Status status = validate(c, desc); !status) return status;

  auto s = std::make_unique<State>();
  s->context = &c;
  s->desc = desc;

  const VkDescriptorSetLayoutBinding bindings[] = {detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)};
  const uint32_t layoutValue =
      desc.layout == SpecularLutLayout::seed ? gpu::kSpecularLutLayoutSeed : gpu::kSpecularLutLayoutWarped;
  const VkSpecializationMapEntry entry{0, 0, sizeof(uint32_t)};
  detail::ComputePipelineDesc pipelineDesc;
  pipelineDesc.name = "specular LUT bake";
  pipelineDesc.spirv = desc.format == VK_FORMAT_R16_SFLOAT ? std::span<const uint32_t>(spirv::specular_lut_bake_r16f_comp)
                                                           : std::span<const uint32_t>(spirv::specular_lut_bake_r32f_comp);
  pipelineDesc.bindings = bindings;
  pipelineDesc.pushConstantSize = sizeof(gpu::SpecularLutBakeConstants);
  pipelineDesc.specializationEntries = std::span(&entry, 1);
  pipelineDesc.specializationData = &layoutValue;
  pipelineDesc.specializationSize = sizeof layoutValue;
  Result<detail::ComputePipeline> pipeline = detail::createComputePipeline(c, pipelineDesc);
  if (!pipeline) return pipeline.status();
  s->pipeline = pipeline.value();

  detail::ImageDesc imageDesc;
  imageDesc.format = desc.format;
  imageDesc.width = desc.width;
  imageDesc.height = desc.height;
  imageDesc.arrayLayers = static_cast<uint32_t>(desc.exponents.size());
  imageDesc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  imageDesc.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  imageDesc.name = "specular LUT";
  Result<detail::GpuImage> table = detail::createImage(c, imageDesc);
  if (!table) return table.status();
  s->table = table.value();

  VkSamplerCreateInfo samplerInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  samplerInfo.magFilter = VK_FILTER_LINEAR;
  samplerInfo.minFilter = VK_FILTER_LINEAR;
  samplerInfo.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  samplerInfo.addressModeU = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  samplerInfo.minLod = 0.0f;
  samplerInfo.maxLod = 0.0f;
  VkResult result =
      detail::nullOnFailure(c.vk.vkCreateSampler(c.device, &samplerInfo, c.allocator, &s->sampler), s->sampler);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateSampler(specular LUT)");

  Result<VkDescriptorPool> pool = detail::createDescriptorPool(c, bindings, 1, "specular LUT bake");
  if (!pool) return pool.status();
  s->pool = pool.value();
  Result<VkDescriptorSet> set = detail::allocateDescriptorSet(c, s->pool, s->pipeline.setLayout, "specular LUT bake");
  if (!set) return set.status();
  s->set = set.value();
  detail::DescriptorWriter(s->set).storageImage(0, s->table.view).update(c);
  return SpecularLutBaker(std::move(s));
}

SpecularLutBaker::SpecularLutBaker(std::unique_ptr<State> state) : state_(std::move(state)) {}
SpecularLutBaker::SpecularLutBaker(SpecularLutBaker&&) noexcept = default;
SpecularLutBaker& SpecularLutBaker::operator=(SpecularLutBaker&&) noexcept = default;
SpecularLutBaker::~SpecularLutBaker() = default;

void SpecularLutBaker::record(VkCommandBuffer cmd) const {
  const State& s = *state_;
  const detail::ContextState& c = *s.context;
  const ImageState storageWrite{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
  // Discards the old contents, after the reads that the previous record handed the table out for.
  const ImageState previous{VK_IMAGE_LAYOUT_UNDEFINED, s.desc.finalState.stages, VK_ACCESS_2_NONE};
  detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(s.table.image, previous, storageWrite)});
  detail::bindCompute(c, cmd, s.pipeline, s.set);
  // One dispatch per layer: each layer has its own exponent, and the layers are independent, so no
  // barrier between them.
  for (uint32_t layer = 0; layer < s.table.arrayLayers; ++layer) {
    const gpu::SpecularLutBakeConstants constants{s.desc.width, s.desc.height, layer, s.desc.exponents[layer]};
    detail::pushConstants(c, cmd, s.pipeline, constants);
    c.vk.vkCmdDispatch(cmd, detail::divideRoundingUp(s.desc.width, gpu::kSpecularLutGroupSize),
                       detail::divideRoundingUp(s.desc.height, gpu::kSpecularLutGroupSize), 1);
  }
  detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(s.table.image, storageWrite, s.desc.finalState)});
}

VkImage SpecularLutBaker::image() const { return state_->table.image; }
VkImageView SpecularLutBaker::view() const { return state_->table.view; }
VkSampler SpecularLutBaker::sampler() const { return state_->sampler; }
VkDescriptorImageInfo SpecularLutBaker::descriptorImageInfo() const {
  return {state_->sampler, state_->table.view, state_->desc.finalState.layout};
}
const SpecularLutDesc& SpecularLutBaker::desc() const { return state_->desc; }
uint32_t SpecularLutBaker::layerCount() const { return state_->table.arrayLayers; }

}  // namespace glint
