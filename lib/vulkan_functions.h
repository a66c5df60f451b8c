// The function table glint calls Vulkan through. The library is compiled with VK_NO_PROTOTYPES, so
// a global vk* call cannot compile: every call goes through a table loaded by core 1.3 names.
#pragma once

#include <vulkan/vulkan_core.h>

namespace glint::detail {

// A failed vkCreate* or vkAllocate* leaves its output handle undefined. Where cleanup destroys what a
// member holds, the call goes through this, which nulls the handle on failure:
//   VkResult result = nullOnFailure(vk.vkCreateSampler(device, &info, allocator, &sampler), sampler);
template <class Handle>
VkResult nullOnFailure(VkResult result, Handle& handle) {
  if (result != VK_SUCCESS) handle = VK_NULL_HANDLE;
  return result;
}

// Functions of the physical device, loaded with vkGetInstanceProcAddr(instance, ...).
#define GLINT_INSTANCE_FUNCTIONS(X)             \
  X(vkGetPhysicalDeviceProperties)              \
  X(vkGetPhysicalDeviceProperties2)             \
  X(vkGetPhysicalDeviceFeatures2)               \
  X(vkGetPhysicalDeviceMemoryProperties)        \
  X(vkGetPhysicalDeviceFormatProperties)        \
  X(vkGetPhysicalDeviceQueueFamilyProperties)   \
  X(vkGetPhysicalDeviceImageFormatProperties)   \
  X(vkEnumerateDeviceExtensionProperties)       \
  X(vkGetDeviceProcAddr)

// Functions of the device, loaded with vkGetDeviceProcAddr when available.
#define GLINT_DEVICE_FUNCTIONS(X)     \
  X(vkCreateImage)                    \
  X(vkDestroyImage)                   \
  X(vkGetImageMemoryRequirements)     \
  X(vkCreateBuffer)                   \
  X(vkDestroyBuffer)                  \
  X(vkGetBufferMemoryRequirements)    \
  X(vkAllocateMemory)                 \
  X(vkFreeMemory)                     \
  X(vkBindImageMemory)                \
  X(vkBindBufferMemory)               \
  X(vkMapMemory)                      \
  X(vkUnmapMemory)                    \
  X(vkFlushMappedMemoryRanges)        \
  X(vkInvalidateMappedMemoryRanges)   \
  X(vkCreateImageView)                \
  X(vkDestroyImageView)               \
  X(vkCreateSampler)                  \
  X(vkDestroySampler)                 \
  X(vkCreateShaderModule)             \
  X(vkDestroyShaderModule)            \
  X(vkCreateComputePipelines)         \
  X(vkCreateGraphicsPipelines)        \
  X(vkDestroyPipeline)                \
  X(vkCreatePipelineLayout)           \
  X(vkDestroyPipelineLayout)          \
  X(vkCreateDescriptorSetLayout)      \
  X(vkDestroyDescriptorSetLayout)     \
  X(vkCreateDescriptorPool)           \
  X(vkDestroyDescriptorPool)          \
  X(vkAllocateDescriptorSets)         \
  X(vkUpdateDescriptorSets)           \
  X(vkCreateQueryPool)                \
  X(vkDestroyQueryPool)               \
  X(vkGetQueryPoolResults)            \
  X(vkCmdBindPipeline)                \
  X(vkCmdBindDescriptorSets)          \
  X(vkCmdPushConstants)               \
  X(vkCmdDispatch)                    \
  X(vkCmdPipelineBarrier2)            \
  X(vkCmdCopyBuffer)                  \
  X(vkCmdCopyBufferToImage)           \
  X(vkCmdCopyImageToBuffer)           \
  X(vkCmdCopyImage)                   \
  X(vkCmdBlitImage)                   \
  X(vkCmdClearColorImage)             \
  X(vkCmdFillBuffer)                  \
  X(vkCmdUpdateBuffer)                \
  X(vkCmdResetQueryPool)              \
  X(vkCmdWriteTimestamp2)             \
  X(vkCmdBeginRendering)              \
  X(vkCmdEndRendering)                \
  X(vkCmdBindVertexBuffers)           \
  X(vkCmdBindIndexBuffer)             \
  X(vkCmdSetViewport)                 \
  X(vkCmdSetScissor)                  \
  X(vkCmdDraw)                        \
  X(vkCmdDrawIndexed)

struct VulkanFunctions {
#define GLINT_DECLARE(name) PFN_##name name = nullptr;
  GLINT_INSTANCE_FUNCTIONS(GLINT_DECLARE)
  GLINT_DEVICE_FUNCTIONS(GLINT_DECLARE)
#undef GLINT_DECLARE
};

// Loads the instance functions through getInstanceProcAddr(instance, ...). Returns the name of the
// first function that came back null, or nullptr when all loaded.
const char* loadInstanceFunctions(VulkanFunctions& table, PFN_vkGetInstanceProcAddr getInstanceProcAddr,
                                  VkInstance instance);

// Loads the device functions through getDeviceProcAddr (or, when null, the table's own
// vkGetDeviceProcAddr, or getInstanceProcAddr). Same return as above.
const char* loadDeviceFunctions(VulkanFunctions& table, PFN_vkGetInstanceProcAddr getInstanceProcAddr,
                                VkInstance instance, PFN_vkGetDeviceProcAddr getDeviceProcAddr, VkDevice device);

}  // namespace glint::detail
