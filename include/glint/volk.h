// glint/volk.h: fill a ContextDesc from volk (header-only, compiled in the engine's code).
//
//   #include <volk.h>
//   #include <glint/volk.h>
//   ...after volkInitialize(), volkLoadInstance(instance) and creating the device:
//   glint::ContextDesc desc = glint::contextDescFromVolk(instance, physicalDevice, device, family,
//                                                        VK_API_VERSION_1_3, &deviceCreateInfo);
//   auto context = glint::Context::create(desc);
//
// glint takes volk's vkGetInstanceProcAddr and vkGetDeviceProcAddr and loads its own table through
// them; volkLoadDevice is not needed for glint (but is harmless).
#pragma once

#ifndef VOLK_H_
#error "include <volk.h> before <glint/volk.h>"
#endif

#include <glint/context.h>

namespace glint {

inline ContextDesc contextDescFromVolk(VkInstance instance, VkPhysicalDevice physicalDevice, VkDevice device,
                                       uint32_t queueFamilyIndex, uint32_t apiVersion,
                                       const VkDeviceCreateInfo* deviceCreateInfo) {
  ContextDesc desc;
  desc.instance = instance;
  desc.physicalDevice = physicalDevice;
  desc.device = device;
  desc.queueFamilyIndex = queueFamilyIndex;
  desc.apiVersion = apiVersion;
  desc.deviceCreateInfo = deviceCreateInfo;
  desc.getInstanceProcAddr = vkGetInstanceProcAddr;  // volk's loaded pointer
  desc.getDeviceProcAddr = vkGetDeviceProcAddr;      // loaded by volkLoadInstance
  return desc;
}

}  // namespace glint
