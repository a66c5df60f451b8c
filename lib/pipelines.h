// Compute pipelines from embedded SPIR-V, and the descriptor sets they bind.
#pragma once

#include <glint/status.h>

#include <cstdint>
#include <span>
#include <vector>

#include "context_state.h"

namespace glint::detail {

struct ComputePipelineDesc {
  const char* name = "pipeline";  // for error messages
  std::span<const uint32_t> spirv;
  // One descriptor set (set = 0) with these bindings, all visible to the compute stage.
  std::span<const VkDescriptorSetLayoutBinding> bindings;
  uint32_t pushConstantSize = 0;
  // Specialization constants (workgroup size, variants), fixed at creation.
  std::span<const VkSpecializationMapEntry> specializationEntries;
  const void* specializationData = nullptr;
  size_t specializationSize = 0;
};

struct ComputePipeline {
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkPipeline pipeline = VK_NULL_HANDLE;
};

Result<ComputePipeline> createComputePipeline(const ContextState& context, const ComputePipelineDesc& desc);
void destroy(const ContextState& context, ComputePipeline& pipeline);

// A binding of `type` at `binding`, one descriptor, for the compute stage.
inline VkDescriptorSetLayoutBinding computeBinding(uint32_t binding, VkDescriptorType type, uint32_t count = 1) {
  return {binding, type, count, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
}

// A pool sized for `setCount` sets of each of the layouts given by their bindings.
Result<VkDescriptorPool> createDescriptorPool(const ContextState& context,
                                              std::span<const VkDescriptorSetLayoutBinding> bindings,
                                              uint32_t setCount, const char* name);
Result<VkDescriptorSet> allocateDescriptorSet(const ContextState& context, VkDescriptorPool pool,
                                              VkDescriptorSetLayout layout, const char* name);

// Writes describing one descriptor set, filled and then applied with update().
class DescriptorWriter {
 public:
  explicit DescriptorWriter(VkDescriptorSet set) : set_(set) {}
  // arrayElement: the element of an arrayed binding (every element must be written: glint does not ask
  // for descriptorBindingPartiallyBound).
  DescriptorWriter& storageImage(uint32_t binding, VkImageView view, uint32_t arrayElement = 0);
  DescriptorWriter& sampledImage(uint32_t binding, VkImageView view, VkSampler sampler,
                                 VkImageLayout layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  DescriptorWriter& storageBuffer(uint32_t binding, VkBuffer buffer, VkDeviceSize size = VK_WHOLE_SIZE);
  DescriptorWriter& uniformBuffer(uint32_t binding, VkBuffer buffer, VkDeviceSize size = VK_WHOLE_SIZE);
  void update(const ContextState& context);

 private:
  DescriptorWriter& add(uint32_t binding, VkDescriptorType type, const VkDescriptorImageInfo* image,
                        const VkDescriptorBufferInfo* buffer, uint32_t arrayElement = 0);
  VkDescriptorSet set_;
  // The infos the writes point at; pointers are taken only in update(), after the last add.
  std::vector<VkDescriptorImageInfo> images_;
  std::vector<VkDescriptorBufferInfo> buffers_;
  std::vector<VkWriteDescriptorSet> writes_;
  struct Pending {
    uint32_t binding;
    VkDescriptorType type;
    int imageIndex;
    int bufferIndex;
    uint32_t arrayElement;
  };
  std::vector<Pending> pending_;
};

// ceil(a / b), in 64 bits so that an a near UINT32_MAX (a step count, say) does not wrap.
inline uint32_t divideRoundingUp(uint32_t a, uint32_t b) { return uint32_t((uint64_t(a) + b - 1) / b); }

// Binds a compute pipeline and its one descriptor set.
inline void bindCompute(const ContextState& context, VkCommandBuffer cmd, const ComputePipeline& pipeline,
                        VkDescriptorSet set) {
  context.vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
  context.vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout, 0, 1, &set, 0, nullptr);
}

template <class Constants>
void pushConstants(const ContextState& context, VkCommandBuffer cmd, const ComputePipeline& pipeline,
                   const Constants& constants) {
  context.vk.vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(Constants), &constants);
}

}  // namespace glint::detail
