// What every glint object reaches through its Context: the function table and the device's facts.
#pragma once

#include <glint/context.h>

#include <string>

#include "vulkan_functions.h"

namespace glint::detail {

struct ContextState {
  VulkanFunctions vk;
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queueFamilyIndex = 0;
  VkQueueFlags queueFlags = 0;  // the family's: which stages its barriers may name
  const VkAllocationCallbacks* allocator = nullptr;
  VkPipelineCache pipelineCache = VK_NULL_HANDLE;
  MessageCallback messageCallback = nullptr;
  void* messageUserData = nullptr;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memoryProperties{};
  VkDeviceSize maxBufferSize = 0;  // VkPhysicalDeviceVulkan13Properties (maintenance4)

  void message(MessageSeverity severity, const std::string& text) const {
    if (messageCallback != nullptr) messageCallback(severity, text.c_str(), messageUserData);
  }
};

// "1.3.230"
std::string versionString(uint32_t version);

}  // namespace glint::detail
