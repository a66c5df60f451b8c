// The synchronization2 helpers every glint barrier goes through: one place to read sync.
#pragma once

#include <glint/image_state.h>

#include <initializer_list>
#include <span>
#include <string>
#include <string_view>

#include "vulkan_functions.h"

namespace glint::detail {

struct ContextState;

inline VkImageSubresourceRange colorRange(uint32_t baseMip = 0, uint32_t mipCount = VK_REMAINING_MIP_LEVELS,
                                          uint32_t baseLayer = 0, uint32_t layerCount = VK_REMAINING_ARRAY_LAYERS) {
  return {VK_IMAGE_ASPECT_COLOR_BIT, baseMip, mipCount, baseLayer, layerCount};
}

// Whether an image in `layout` still holds its contents (a barrier from UNDEFINED or PREINITIALIZED
// may discard them).
inline bool keepsContents(VkImageLayout layout) {
  return layout != VK_IMAGE_LAYOUT_UNDEFINED && layout != VK_IMAGE_LAYOUT_PREINITIALIZED;
}

// The stages only a queue family with VK_QUEUE_GRAPHICS_BIT may name in a barrier (the Vulkan spec's
// table of supported pipeline stages), in core and the KHR and EXT extensions (vendor stages are not
// checked); glint's queue family always has compute, which covers the rest that glint's callers name
// (compute, transfer, host, all commands, draw indirect, conditional rendering). Video and optical-flow
// stages belong to queue families glint cannot run on.
inline constexpr VkPipelineStageFlags2 kGraphicsOnlyStages =
    VK_PIPELINE_STAGE_2_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
    VK_PIPELINE_STAGE_2_TESSELLATION_CONTROL_SHADER_BIT | VK_PIPELINE_STAGE_2_TESSELLATION_EVALUATION_SHADER_BIT |
    VK_PIPELINE_STAGE_2_GEOMETRY_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT |
    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT |
    VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT | VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT |
    VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT | VK_PIPELINE_STAGE_2_TRANSFORM_FEEDBACK_BIT_EXT |
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADING_RATE_ATTACHMENT_BIT_KHR | VK_PIPELINE_STAGE_2_FRAGMENT_DENSITY_PROCESS_BIT_EXT |
    VK_PIPELINE_STAGE_2_TASK_SHADER_BIT_EXT | VK_PIPELINE_STAGE_2_MESH_SHADER_BIT_EXT;

// Why glint's barriers cannot name `stages`, the stages of an ImageState handed over as `field`, on
// the queue family of `context`: graphics stages on a family without graphics (a compute queue); empty
// when they can. The message names the family and the stages.
std::string queueStagesProblem(const ContextState& context, VkPipelineStageFlags2 stages, std::string_view field);

// Why glint cannot hand one of its outputs, `image` ("the surface"), out in `state`, the layout, stages
// and accesses of the engine's reads of it, as a message that starts with `field`; empty when it can.
// The layout must be one the image can be read in: GENERAL, SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL
// and, with `transferSource`, TRANSFER_SRC_OPTIMAL. The stages and accesses must both be named: the
// hand-out barrier orders glint's writes before those stages and makes them visible to those accesses,
// so with either empty the engine's reads would race the writes.
// The stages must also be ones the queue family of `context` can name (queueStagesProblem).
std::string readerStateProblem(const ContextState& context, const ImageState& state, std::string_view field,
                               std::string_view image, bool transferSource);

// Why glint cannot hand an engine image (`image`, "the normal map") back in `after`, the state of the
// engine's next use, as a message that starts with `field`; empty when it can. glint held the image in
// `heldLayout`. The layout must keep the contents; the stages must be named and be ones glint's queue
// family can name; and when the layout changes, the accesses must be named too, since the transition
// writes the image and only the named accesses see those writes.
std::string handBackProblem(const ContextState& context, const ImageState& after, VkImageLayout heldLayout,
                            std::string_view field, std::string_view image);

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
