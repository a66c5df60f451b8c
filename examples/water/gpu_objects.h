// The few Vulkan objects the pond demo makes for itself, the way an engine's own code would: plain
// structs of handles, created and destroyed explicitly. (glint's own helpers are private to glint.)
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace pond {

// The demo is a program, not a library: a failed Vulkan call ends it with a message naming the call.
inline void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS) throw std::runtime_error(std::string(what) + " failed: VkResult " + std::to_string(result));
}

struct GpuImage {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkExtent2D extent{};
};

struct GpuBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* mapped = nullptr;  // host-visible, coherent, persistently mapped
  VkDeviceSize size = 0;
};

class GpuObjects {
 public:
  GpuObjects(VkPhysicalDevice physicalDevice, VkDevice device);

  GpuImage createImage(VkFormat format, VkExtent2D extent, VkImageUsageFlags usage,
                       VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);
  GpuBuffer createBuffer(VkDeviceSize size, VkBufferUsageFlags usage, std::span<const std::byte> contents = {});
  VkShaderModule createShader(std::span<const uint32_t> spirv);
  // A compute pipeline from one shader's SPIR-V (entry point main); the module is not kept.
  VkPipeline createComputePipeline(std::span<const uint32_t> spirv, VkPipelineLayout layout,
                                   const VkSpecializationInfo* specialization = nullptr);
  void destroy(GpuImage& image);
  void destroy(GpuBuffer& buffer);

  VkDevice device() const { return device_; }

 private:
  VkDeviceMemory allocate(const VkMemoryRequirements& requirements, VkMemoryPropertyFlags properties);
  VkDevice device_;
  VkPhysicalDeviceMemoryProperties memory_{};
};

// Per frame in flight: a command pool with one primary command buffer, and a fence created signalled.
struct FrameSlot {
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
};
FrameSlot createFrameSlot(VkDevice device, uint32_t queueFamily);
void destroy(VkDevice device, FrameSlot& slot);

// Begins dynamic rendering into one colour view covering `extent` (plus an optional depth attachment)
// and sets the viewport and scissor to it.
void beginColorPass(VkCommandBuffer cmd, VkImageView color, VkExtent2D extent, VkAttachmentLoadOp load,
                    const VkRenderingAttachmentInfo* depth = nullptr);

// The one image barrier helper of the demo (synchronization2).
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout oldLayout,
                  VkImageLayout newLayout, VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess, uint32_t layerCount = 1);

}  // namespace pond
