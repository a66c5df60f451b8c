// The synchronization2 helpers every glint barrier goes through: one place to read sync.
#pragma once

#include <glint/image_state.h>

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include "vulkan_functions.h"

namespace glint::detail {

inline VkImageSubresourceRange colorRange(uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS,
                                          uint32_t baseLayer = 0, uint32_t layerCount = VK_REMAINING_ARRAY_LAYERS) {
  return {VK_IMAGE_ASPECT_COLOR_BIT, baseMip, mipCount, baseLayer, layerCount};
}

// Why glint cannot hand one of its outputs, `image` ("the surface"), out in `state`, the layout, stages
// and accesses of the engine's reads of it, as a message that starts with `field`; empty when it can.
// The layout must be one the image can be read in: GENERAL, SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL
// and, with `transferSource`, TRANSFER_SRC_OPTIMAL. The stages and accesses must both be named: the
// hand-out barrier orders glint's writes before those stages and makes them visible to those accesses,
// so with either empty the engine's reads would race the writes.
std::string readerStateProblem(const ImageState& state, std::string_view field, std::string_view image,
                               bool transferSource);

// A barrier from the state `from` (what last touched the image) to `to` (what touches it next).
// from.layout = UNDEFINED discards the contents.
inline VkImageMemoryBarrier2 imageBarrier(VkImage image, const ImageState& from, const ImageState& to,
                                          VkImageSubresourceRange range = colorRange()) {
  VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  barrier.srcStageMask = from.stages;
  barrier.srcAccessMask = from.access;
  barrier.dstStageMask = to.stages;
  barrier.dstAccessMask = to.access;
  barrier.oldLayout = from.layout;
  barrier.newLayout = to.layout;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image;
  barrier.subresourceRange = range;
  return barrier;
}

inline VkMemoryBarrier2 memoryBarrier(VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess,
                                      VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess) {
  VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  barrier.srcStageMask = srcStages;
  barrier.srcAccessMask = srcAccess;
  barrier.dstStageMask = dstStages;
  barrier.dstAccessMask = dstAccess;
  return barrier;
}

inline void pipelineBarrier(const VulkanFunctions& vk, VkCommandBuffer cmd,
                            std::span<const VkImageMemoryBarrier2> images,
                            std::span<const VkMemoryBarrier2> memory = {},
                            std::span<const VkBufferMemoryBarrier2> buffers = {}) {
  if (images.empty() && memory.empty() && buffers.empty()) return;
  VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  dependency.memoryBarrierCount = static_cast<uint32_t>(memory.size());
  dependency.pMemoryBarriers = memory.data();
  dependency.bufferMemoryBarrierCount = static_cast<uint32_t>(buffers.size());
  dependency.pBufferMemoryBarriers = buffers.data();
  dependency.imageMemoryBarrierCount = static_cast<uint32_t>(images.size());
  dependency.pImageMemoryBarriers = images.data();
  vk.vkCmdPipelineBarrier2(cmd, &dependency);
}

inline void pipelineBarrier(const VulkanFunctions& vk, VkCommandBuffer cmd,
                            std::initializer_list<VkImageMemoryBarrier2> images) {
  pipelineBarrier(vk, cmd, std::span<const VkImageMemoryBarrier2>(images.begin(), images.size()));
}

// Compute writes (storage images or buffers) made visible to compute reads and writes.
inline void computeToComputeBarrier(const VulkanFunctions& vk, VkCommandBuffer cmd) {
  const VkMemoryBarrier2 barrier = memoryBarrier(
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  pipelineBarrier(vk, cmd, {}, std::span(&barrier, 1));
}

}  // namespace glint::detail
