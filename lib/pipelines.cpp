#include "pipelines.h"

#include <string>

namespace glint::detail {

Result<ComputePipeline> createComputePipeline(const ContextState& context, const ComputePipelineDesc& desc) {
  const VulkanFunctions& vk = context.vk;
  ComputePipeline out;
  auto fail = [&](VkResult result, const char* call) {
    destroy(context, out);
    return Status::vulkan(result, std::string(call) + " for " + desc.name);
  };

  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = static_cast<uint32_t>(desc.bindings.size());
  setInfo.pBindings = desc.bindings.data();
  VkResult result =
      nullOnFailure(vk.vkCreateDescriptorSetLayout(context.device, &setInfo, context.allocator, &out.setLayout),
                    out.setLayout);
  if (result != VK_SUCCESS) return fail(result, "vkCreateDescriptorSetLayout");

  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, desc.pushConstantSize};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &out.setLayout;
  layoutInfo.pushConstantRangeCount = desc.pushConstantSize > 0 ? 1 : 0;
  layoutInfo.pPushConstantRanges = &range;
  result = nullOnFailure(vk.vkCreatePipelineLayout(context.device, &layoutInfo, context.allocator, &out.layout),
                         out.layout);
  if (result != VK_SUCCESS) return fail(result, "vkCreatePipelineLayout");

  VkShaderModuleCreateInfo moduleInfo{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  moduleInfo.codeSize = desc.spirv.size_bytes();
  moduleInfo.pCode = desc.spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  result = vk.vkCreateShaderModule(context.device, &moduleInfo, context.allocator, &module);
  if (result != VK_SUCCESS) return fail(result, "vkCreateShaderModule");

  VkSpecializationInfo specialization{};
  specialization.mapEntryCount = static_cast<uint32_t>(desc.specializationEntries.size());
  specialization.pMapEntries = desc.specializationEntries.data();
  specialization.dataSize = desc.specializationSize;
  specialization.pData = desc.specializationData;

  VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  pipelineInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  pipelineInfo.stage.module = module;
  pipelineInfo.stage.pName = "main";
  pipelineInfo.stage.pSpecializationInfo = desc.specializationEntries.empty() ? nullptr : &specialization;
  pipelineInfo.layout = out.layout;
  result = nullOnFailure(vk.vkCreateComputePipelines(context.device, context.pipelineCache, 1, &pipelineInfo,
                                                     context.allocator, &out.pipeline),
                         out.pipeline);
  vk.vkDestroyShaderModule(context.device, module, context.allocator);
  if (result != VK_SUCCESS) return fail(result, "vkCreateComputePipelines");
  return out;
}

void destroy(const ContextState& context, ComputePipeline& pipeline) {
  const VulkanFunctions& vk = context.vk;
  if (pipeline.pipeline != VK_NULL_HANDLE) vk.vkDestroyPipeline(context.device, pipeline.pipeline, context.allocator);
  if (pipeline.layout != VK_NULL_HANDLE)
    vk.vkDestroyPipelineLayout(context.device, pipeline.layout, context.allocator);
  if (pipeline.setLayout != VK_NULL_HANDLE)
    vk.vkDestroyDescriptorSetLayout(context.device, pipeline.setLayout, context.allocator);
  pipeline = {};
}

Result<VkDescriptorPool> createDescriptorPool(const ContextState& context,
                                              std::span<const VkDescriptorSetLayoutBinding> bindings,
                                              uint32_t setCount, const char* name) {
  std::vector<VkDescriptorPoolSize> sizes;
  for (const VkDescriptorSetLayoutBinding& binding : bindings) {
    bool merged = false;
    for (VkDescriptorPoolSize& size : sizes) {
      if (size.type == binding.descriptorType) {
        size.descriptorCount += binding.descriptorCount * setCount;
        merged = true;
      }
    }
    if (!merged) sizes.push_back({binding.descriptorType, binding.descriptorCount * setCount});
  }
  VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  info.maxSets = setCount;
  info.poolSizeCount = static_cast<uint32_t>(sizes.size());
  info.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VkResult result = context.vk.vkCreateDescriptorPool(context.device, &info, context.allocator, &pool);
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkCreateDescriptorPool for ") + name);
  return pool;
}

Result<VkDescriptorSet> allocateDescriptorSet(const ContextState& context, VkDescriptorPool pool,
                                              VkDescriptorSetLayout layout, const char* name) {
  VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  info.descriptorPool = pool;
  info.descriptorSetCount = 1;
  info.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkResult result = context.vk.vkAllocateDescriptorSets(context.device, &info, &set);
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkAllocateDescriptorSets for ") + name);
  return set;
}

DescriptorWriter& DescriptorWriter::add(uint32_t binding, VkDescriptorType type, const VkDescriptorImageInfo* image,
                                        const VkDescriptorBufferInfo* buffer, uint32_t arrayElement) {
  Pending pending{binding, type, -1, -1, arrayElement};
  if (image != nullptr) {
    pending.imageIndex = static_cast<int>(images_.size());
    images_.push_back(*image);
  }
  if (buffer != nullptr) {
    pending.bufferIndex = static_cast<int>(buffers_.size());
    buffers_.push_back(*buffer);
  }
  pending_.push_back(pending);
  return *this;
}

DescriptorWriter& DescriptorWriter::storageImage(uint32_t binding, VkImageView view, uint32_t arrayElement) {
  const VkDescriptorImageInfo info{VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL};
  return add(binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, &info, nullptr, arrayElement);
}

DescriptorWriter& DescriptorWriter::sampledImage(uint32_t binding, VkImageView view, VkSampler sampler,
                                                 VkImageLayout layout) {
  const VkDescriptorImageInfo info{sampler, view, layout};
  return add(binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &info, nullptr);
}

DescriptorWriter& DescriptorWriter::storageBuffer(uint32_t binding, VkBuffer buffer, VkDeviceSize size) {
  const VkDescriptorBufferInfo info{buffer, 0, size};
  return add(binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, nullptr, &info);
}

DescriptorWriter& DescriptorWriter::uniformBuffer(uint32_t binding, VkBuffer buffer, VkDeviceSize size) {
  const VkDescriptorBufferInfo info{buffer, 0, size};
  return add(binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &info);
}

void DescriptorWriter::update(const ContextState& context) {
  // The infos are complete now, so pointers into them stay valid while the writes are applied.
  writes_.clear();
  for (const Pending& pending : pending_) {
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set_;
    write.dstBinding = pending.binding;
    write.dstArrayElement = pending.arrayElement;
    write.descriptorCount = 1;
    write.descriptorType = pending.type;
    write.pImageInfo = pending.imageIndex >= 0 ? &images_[pending.imageIndex] : nullptr;
    write.pBufferInfo = pending.bufferIndex >= 0 ? &buffers_[pending.bufferIndex] : nullptr;
    writes_.push_back(write);
  }
  context.vk.vkUpdateDescriptorSets(context.device, static_cast<uint32_t>(writes_.size()), writes_.data(), 0, nullptr);
}

}  // namespace glint::detail
