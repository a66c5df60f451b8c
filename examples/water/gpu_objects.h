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
  void destroy(GpuImage& image);
  void destroy(GpuBuffer& buffer);

  VkDevice device() const { return device_; }

 private:
  VkDeviceMemory allocate(const VkMemoryRequirements& requirements, VkMemoryPropertyFlags properties);
  VkDevice device_;
  VkPhysicalDeviceMemoryProperties memory_{};
};

// The one image barrier helper of the demo (synchronization2).
void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout oldLayout,
                  VkImageLayout newLayout, VkPipelineStageFlags2 srcStages, VkAccessFlags2 srcAccess,
                  VkPipelineStageFlags2 dstStages, VkAccessFlags2 dstAccess);

}  // namespace pond
