#include "vulkan_functions.h"

namespace glint::detail {

const char* loadInstanceFunctions(VulkanFunctions& table, PFN_vkGetInstanceProcAddr getInstanceProcAddr,
                                  VkInstance instance) {
#define GLINT_LOAD(name)                                                                       \
  table.name = reinterpret_cast<PFN_##name>(getInstanceProcAddr(instance, #name));          \
  if (table.name == nullptr) return #name;
  GLINT_INSTANCE_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD
  return nullptr;
}

const char* loadDeviceFunctions(VulkanFunctions& table, PFN_vkGetInstanceProcAddr getInstanceProcAddr,
                                VkInstance instance, PFN_vkGetDeviceProcAddr getDeviceProcAddr, VkDevice device) {
  if (getDeviceProcAddr == nullptr) getDeviceProcAddr = table.vkGetDeviceProcAddr;
  auto load = [&](const char* name) -> PFN_vkVoidFunction {
    PFN_vkVoidFunction fn = getDeviceProcAddr != nullptr ? getDeviceProcAddr(device, name) : nullptr;
    return fn != nullptr ? fn : getInstanceProcAddr(instance, name);
  };
#define GLINT_LOAD(name)                                  \
  table.name = reinterpret_cast<PFN_##name>(load(#name)); \
  if (table.name == nullptr) return #name;
  GLINT_DEVICE_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD
  return nullptr;
}

}  // namespace glint::detail
