// Images, buffers and their memory: plain structs of handles with explicit destroy.
#pragma once

#include <glint/status.h>

#include <cstdint>
#include <string>

#include "context_state.h"

namespace glint::detail {

struct ImageDesc {
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t mipLevels = 1;
  uint32_t arrayLayers = 1;
  VkImageUsageFlags usage = 0;
  VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D;  // the view over every level and layer
  const char* name = "image";                        // for error messages
};

struct GpuImage {
  VkImage image = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;  // all levels and layers
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0, height = 0, mipLevels = 1, arrayLayers = 1;
  VkDeviceSize memorySize = 0;
  std::string name;  // ImageDesc::name, for the messages of what is made from it later (createMipView)
};

// Device-local image with a view over all of it. Refuses, before creating anything, what Vulkan would
// not accept: a zero size, a format without that usage, a size, level or layer count beyond the device's
// limits (invalidArgument or unsupportedFormat), and memory larger than its heap (outOfMemory). On
// failure nothing is left allocated.
Result<GpuImage> createImage(const ContextState& context, const ImageDesc& desc);
// A view of one mip level (and all layers) of `image`, for binding one level as a storage image.
Result<VkImageView> createMipView(const ContextState& context, const GpuImage& image, uint32_t mip,
                                  VkImageViewType viewType = VK_IMAGE_VIEW_TYPE_2D);
void destroy(const ContextState& context, GpuImage& image);

struct GpuBuffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  void* mapped = nullptr;  // non-null for host-visible buffers (persistently mapped, coherent)
};

enum class MemoryUse { deviceLocal, hostVisible };

// Refuses a size of 0 or beyond maxBufferSize (invalidArgument) and memory larger than its heap
// (outOfMemory) before creating anything. On failure nothing is left allocated.
Result<GpuBuffer> createBuffer(const ContextState& context, VkDeviceSize size, VkBufferUsageFlags usage,
                               MemoryUse use, const char* name);
void destroy(const ContextState& context, GpuBuffer& buffer);

// Bytes per texel of the uncompressed color formats glint uses; 0 for others.
uint32_t bytesPerTexel(VkFormat format);

// Mip chain length of a width x height image (floor sizing, as Vulkan does).
uint32_t mipCount(uint32_t width, uint32_t height);

}  // namespace glint::detail
