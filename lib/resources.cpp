#include "resources.h"

#include <algorithm>
#include <bit>
#include <string>

namespace glint::detail {

namespace {

Result<VkDeviceMemory> allocate(const ContextState& context, const VkMemoryRequirements& requirements,
                                VkMemoryPropertyFlags wanted, const char* name) {
  const VkPhysicalDeviceMemoryProperties& memory = context.memoryProperties;
  VkDeviceSize largestHeap = 0;  // of the memory types that fit
  VkResult deviceFull = VK_SUCCESS;  // a type whose heap is full: the next suitable type may still have room
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if (!(requirements.memoryTypeBits & (1u << i))) continue;
    if ((memory.memoryTypes[i].propertyFlags & wanted) != wanted) continue;
    // Asking for more than the heap holds is invalid usage (VUID-vkAllocateMemory-pAllocateInfo-01713),
    // not an allocation that fails, so it is refused here.
    const VkDeviceSize heap = memory.memoryHeaps[memory.memoryTypes[i].heapIndex].size;
    largestHeap = std::max(largestHeap, heap);
    if (requirements.size > heap) continue;
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = requirements.size;
    info.memoryTypeIndex = i;
    VkDeviceMemory handle = VK_NULL_HANDLE;
    VkResult result = context.vk.vkAllocateMemory(context.device, &info, context.allocator, &handle);
    if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY) {
      deviceFull = result;
      continue;
    }
    if (result != VK_SUCCESS)
      return Status::vulkan(result, std::string("vkAllocateMemory(") + std::to_string(requirements.size) +
                                        " bytes for " + name + ")");
    return handle;
  }
  if (deviceFull != VK_SUCCESS)
    return Status::vulkan(deviceFull, std::string("vkAllocateMemory(") + std::to_string(requirements.size) +
                                          " bytes for " + name + ") in every memory type that fits");
  if (largestHeap > 0)
    return Status::error(ErrorCode::outOfMemory, std::string(name) + " needs " + std::to_string(requirements.size) +
                                                     " bytes of device memory, more than its largest heap holds (" +
                                                     std::to_string(largestHeap) + " bytes)");
  return Status::error(ErrorCode::outOfMemory, std::string("no memory type fits ") + name);
}

Status invalid(const std::string& text) { return Status::error(ErrorCode::invalidArgument, text); }

// What vkCreateImage would reject as invalid usage, refused first with the field that is wrong.
Status checkImage(const ContextState& context, const ImageDesc& desc) {
  const std::string name = std::string("image '") + desc.name + "'";
  if (desc.width == 0 || desc.height == 0 || desc.mipLevels == 0 || desc.arrayLayers == 0)
    return invalid(name + ": width, height, mipLevels and arrayLayers must not be 0 (" + std::to_string(desc.width) +
                   " x " + std::to_string(desc.height) + ", " + std::to_string(desc.mipLevels) + " levels, " +
                   std::to_string(desc.arrayLayers) + " layers)");
  VkImageFormatProperties supported{};
  const VkResult result = context.vk.vkGetPhysicalDeviceImageFormatProperties(
      context.physicalDevice, desc.format, VK_IMAGE_TYPE_2D, VK_IMAGE_TILING_OPTIMAL, desc.usage, 0, &supported);
  if (result == VK_ERROR_FORMAT_NOT_SUPPORTED)
    return Status::error(ErrorCode::unsupportedFormat, name + ": format " + std::to_string(desc.format) +
                                                           " does not support usage " + std::to_string(desc.usage) +
                                                           " on this device");
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkGetPhysicalDeviceImageFormatProperties(" + name + ")");
  const uint32_t largest = context.properties.limits.maxImageDimension2D;
  if (desc.width > largest || desc.height > largest || desc.width > supported.maxExtent.width ||
      desc.height > supported.maxExtent.height)
    return invalid(name + ": " + std::to_string(desc.width) + " x " + std::to_string(desc.height) +
                   " is larger than the device allows (" + std::to_string(std::min(largest, supported.maxExtent.width)) +
                   " x " + std::to_string(std::min(largest, supported.maxExtent.height)) + ")");
  if (desc.mipLevels > mipCount(desc.width, desc.height) || desc.mipLevels > supported.maxMipLevels)
    return invalid(name + ": " + std::to_string(desc.mipLevels) + " mip levels, more than a " +
                   std::to_string(desc.width) + " x " + std::to_string(desc.height) + " image has");
  if (desc.arrayLayers > supported.maxArrayLayers)
    return invalid(name + ": " + std::to_string(desc.arrayLayers) + " array layers, more than the device allows (" +
                   std::to_string(supported.maxArrayLayers) + ")");
  return {};
}

}  // namespace

Result<GpuImage> createImage(const ContextState& context, const ImageDesc& desc) {
  if (Status status = checkImage(context, desc); !status) return status;
  GpuImage out;
  out.format = desc.format;
  out.width = desc.width;
  out.height = desc.height;
  out.mipLevels = desc.mipLevels;
  out.arrayLayers = desc.arrayLayers;
  out.name = desc.name;

  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, 1};
  info.mipLevels = desc.mipLevels;
  info.arrayLayers = desc.arrayLayers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkResult result = context.vk.vkCreateImage(context.device, &info, context.allocator, &out.image);
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkCreateImage(") + desc.name + ")");

  VkMemoryRequirements requirements{};
  context.vk.vkGetImageMemoryRequirements(context.device, out.image, &requirements);
  Result<VkDeviceMemory> memory = allocate(context, requirements, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, desc.name);
  if (!memory) {
    destroy(context, out);
    return memory.status();
  }
  out.memory = memory.value();
  out.memorySize = requirements.size;
  result = context.vk.vkBindImageMemory(context.device, out.image, out.memory, 0);
  if (result != VK_SUCCESS) {
    destroy(context, out);
    return Status::vulkan(result, std::string("vkBindImageMemory(") + desc.name + ")");
  }

  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = out.image;
  view.viewType = desc.viewType;
  view.format = desc.format;
  view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, desc.mipLevels, 0, desc.arrayLayers};
  result = nullOnFailure(context.vk.vkCreateImageView(context.device, &view, context.allocator, &out.view), out.view);
  if (result != VK_SUCCESS) {
    destroy(context, out);
    return Status::vulkan(result, std::string("vkCreateImageView(") + desc.name + ")");
  }
  return out;
}

Result<VkImageView> createMipView(const ContextState& context, const GpuImage& image, uint32_t mip,
                                  VkImageViewType viewType) {
  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = image.image;
  view.viewType = viewType;
  view.format = image.format;
  view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, mip, 1, 0, image.arrayLayers};
  VkImageView handle = VK_NULL_HANDLE;
  VkResult result = context.vk.vkCreateImageView(context.device, &view, context.allocator, &handle);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateImageView(" + image.name + ", mip " + std::to_string(mip) + ")");
  return handle;
}

void destroy(const ContextState& context, GpuImage& image) {
  if (image.view != VK_NULL_HANDLE) context.vk.vkDestroyImageView(context.device, image.view, context.allocator);
  if (image.image != VK_NULL_HANDLE) context.vk.vkDestroyImage(context.device, image.image, context.allocator);
  if (image.memory != VK_NULL_HANDLE) context.vk.vkFreeMemory(context.device, image.memory, context.allocator);
  image = {};
}

Result<GpuBuffer> createBuffer(const ContextState& context, VkDeviceSize size, VkBufferUsageFlags usage,
                               MemoryUse use, const char* name) {
  if (size == 0) return invalid(std::string("buffer '") + name + "': size 0");
  if (size > context.maxBufferSize)
    return invalid(std::string("buffer '") + name + "': " + std::to_string(size) +
                   " bytes, more than the device's maxBufferSize (" + std::to_string(context.maxBufferSize) + ")");
  GpuBuffer out;
  out.size = size;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkResult result = context.vk.vkCreateBuffer(context.device, &info, context.allocator, &out.buffer);
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkCreateBuffer(") + name + ")");

  VkMemoryRequirements requirements{};
  context.vk.vkGetBufferMemoryRequirements(context.device, out.buffer, &requirements);
  const VkMemoryPropertyFlags wanted = use == MemoryUse::hostVisible
                                           ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                           : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  Result<VkDeviceMemory> memory = allocate(context, requirements, wanted, name);
  if (!memory) {
    destroy(context, out);
    return memory.status();
  }
  out.memory = memory.value();
  result = context.vk.vkBindBufferMemory(context.device, out.buffer, out.memory, 0);
  if (result == VK_SUCCESS && use == MemoryUse::hostVisible)
    result = context.vk.vkMapMemory(context.device, out.memory, 0, VK_WHOLE_SIZE, 0, &out.mapped);
  if (result != VK_SUCCESS) {
    destroy(context, out);
    return Status::vulkan(result, std::string("binding or mapping the memory of ") + name);
  }
  return out;
}

void destroy(const ContextState& context, GpuBuffer& buffer) {
  if (buffer.buffer != VK_NULL_HANDLE) context.vk.vkDestroyBuffer(context.device, buffer.buffer, context.allocator);
  if (buffer.memory != VK_NULL_HANDLE) context.vk.vkFreeMemory(context.device, buffer.memory, context.allocator);
  buffer = {};
}

uint32_t bytesPerTexel(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM: return 1;
    case VK_FORMAT_R8G8_UNORM: return 2;
    case VK_FORMAT_R16_SFLOAT: return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_R16G16_UNORM:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT: return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R16G16B16A16_UNORM:
    case VK_FORMAT_R32G32_SFLOAT: return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
    default: return 0;
  }
}

uint32_t mipCount(uint32_t width, uint32_t height) {
  const uint32_t largest = width > height ? width : height;
  return largest == 0 ? 0 : static_cast<uint32_t>(std::bit_width(largest));
}

}  // namespace glint::detail
