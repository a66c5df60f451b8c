#include <glint/context.h>

#include <string>
#include <vector>

#include "context_state.h"

namespace glint {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::ok: return "ok";
    case ErrorCode::invalidArgument: return "invalid argument";
    case ErrorCode::missingFeature: return "missing feature";
    case ErrorCode::unsupportedFormat: return "unsupported format";
    case ErrorCode::vulkanError: return "Vulkan error";
    case ErrorCode::outOfMemory: return "out of memory";
    case ErrorCode::ioError: return "I/O error";
    case ErrorCode::invalidFile: return "invalid file";
  }
  return "unknown error";
}

static const char* vkResultName(VkResult result) {
  switch (result) {
#define GLINT_CASE(r) case r: return #r;
    GLINT_CASE(VK_SUCCESS)
    GLINT_CASE(VK_NOT_READY)
    GLINT_CASE(VK_TIMEOUT)
    GLINT_CASE(VK_INCOMPLETE)
    GLINT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    GLINT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    GLINT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    GLINT_CASE(VK_ERROR_DEVICE_LOST)
    GLINT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    GLINT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    GLINT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    GLINT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    GLINT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    GLINT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    GLINT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    GLINT_CASE(VK_ERROR_FRAGMENTED_POOL)
    GLINT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    GLINT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    GLINT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    GLINT_CASE(VK_SUBOPTIMAL_KHR)
#undef GLINT_CASE
    default: return "VkResult";
  }
}

Status Status::vulkan(VkResult result, std::string what) {
  ErrorCode code = (result == VK_ERROR_OUT_OF_HOST_MEMORY || result == VK_ERROR_OUT_OF_DEVICE_MEMORY)
                       ? ErrorCode::outOfMemory
                       : ErrorCode::vulkanError;
  return Status(code, result, what + " failed: " + vkResultName(result) + " (" + std::to_string(result) + ")");
}

namespace detail {
std::string versionString(uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." + std::to_string(VK_API_VERSION_MINOR(version)) +
         "." + std::to_string(VK_API_VERSION_PATCH(version));
}
}  // namespace detail

DeviceRequirements deviceRequirements() {
  DeviceRequirements requirements;
  requirements.features.shaderStorageImageExtendedFormats = VK_TRUE;
  requirements.features13.synchronization2 = VK_TRUE;
  requirements.features13.maintenance4 = VK_TRUE;
  return requirements;
}

namespace {

using detail::versionString;

// The features an engine enabled, gathered from the create info it used for its device.
struct EnabledFeatures {
  bool synchronization2 = false;
  bool maintenance4 = false;
  bool shaderStorageImageExtendedFormats = false;
};

EnabledFeatures enabledFeatures(const VkDeviceCreateInfo& info) {
  EnabledFeatures enabled;
  if (info.pEnabledFeatures != nullptr)
    enabled.shaderStorageImageExtendedFormats = info.pEnabledFeatures->shaderStorageImageExtendedFormats;
  for (auto* next = static_cast<const VkBaseInStructure*>(info.pNext); next != nullptr; next = next->pNext) {
    switch (next->sType) {
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2:
        enabled.shaderStorageImageExtendedFormats |=
            reinterpret_cast<const VkPhysicalDeviceFeatures2*>(next)->features.shaderStorageImageExtendedFormats;
        break;
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES:
        enabled.synchronization2 |= reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(next)->synchronization2;
        enabled.maintenance4 |= reinterpret_cast<const VkPhysicalDeviceVulkan13Features*>(next)->maintenance4;
        break;
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_4_FEATURES:
        enabled.maintenance4 |= reinterpret_cast<const VkPhysicalDeviceMaintenance4Features*>(next)->maintenance4;
        break;
      case VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SYNCHRONIZATION_2_FEATURES:
        enabled.synchronization2 |=
            reinterpret_cast<const VkPhysicalDeviceSynchronization2Features*>(next)->synchronization2;
        break;
      default: break;
    }
  }
  return enabled;
}

Status missing(const std::string& text) { return Status::error(ErrorCode::missingFeature, text); }

// Checks what a physical device supports (not what was enabled). `table` holds instance functions.
// `queueFlags`, when given, receives the queue family's flags.
Status checkSupport(const detail::VulkanFunctions& vk, VkPhysicalDevice physicalDevice, uint32_t queueFamilyIndex,
                    VkQueueFlags* queueFlags = nullptr) {
  VkPhysicalDeviceProperties properties{};
  vk.vkGetPhysicalDeviceProperties(physicalDevice, &properties);
  if (properties.apiVersion < VK_API_VERSION_1_3)
    return missing(std::string("physical device '") + properties.deviceName + "' supports Vulkan " +
                   versionString(properties.apiVersion) + ": glint needs 1.3");

  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &features13};
  vk.vkGetPhysicalDeviceFeatures2(physicalDevice, &features);
  if (!features13.synchronization2)
    return missing(std::string("physical device '") + properties.deviceName + "' lacks synchronization2");
  if (!features13.maintenance4)
    return missing(std::string("physical device '") + properties.deviceName + "' lacks maintenance4");
  if (!features.features.shaderStorageImageExtendedFormats)
    return missing(std::string("physical device '") + properties.deviceName +
                   "' lacks shaderStorageImageExtendedFormats");
  const uint32_t invocations = properties.limits.maxComputeWorkGroupInvocations;
  const uint32_t needed = deviceRequirements().minComputeWorkGroupInvocations;
  if (invocations < needed)
    return missing(std::string("physical device '") + properties.deviceName + "' has maxComputeWorkGroupInvocations = " +
                   std::to_string(invocations) + ": glint's compute passes need " + std::to_string(needed) +
                   " (16 x 16 workgroups)");

  uint32_t familyCount = 0;
  vk.vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  vk.vkGetPhysicalDeviceQueueFamilyProperties(physicalDevice, &familyCount, families.data());
  if (queueFamilyIndex >= familyCount)
    return Status::error(ErrorCode::invalidArgument, "queueFamilyIndex = " + std::to_string(queueFamilyIndex) +
                                                         ": the device has " + std::to_string(familyCount) +
                                                         " queue families");
  if (!(families[queueFamilyIndex].queueFlags & VK_QUEUE_COMPUTE_BIT))
    return missing("queue family " + std::to_string(queueFamilyIndex) + " has no compute support");
  if (queueFlags != nullptr) *queueFlags = families[queueFamilyIndex].queueFlags;
  return {};
}

}  // namespace

Status checkPhysicalDevice(VkInstance instance, VkPhysicalDevice physicalDevice, uint32_t queueFamilyIndex,
                           PFN_vkGetInstanceProcAddr getInstanceProcAddr) {
  if (instance == VK_NULL_HANDLE || physicalDevice == VK_NULL_HANDLE || getInstanceProcAddr == nullptr)
    return Status::error(ErrorCode::invalidArgument,
                         "checkPhysicalDevice: instance, physicalDevice and getInstanceProcAddr must not be null");
  detail::VulkanFunctions vk;
  if (const char* name = detail::loadInstanceFunctions(vk, getInstanceProcAddr, instance))
    return Status::error(ErrorCode::missingFeature, std::string("getInstanceProcAddr returned null for ") + name);
  return checkSupport(vk, physicalDevice, queueFamilyIndex);
}

Result<Context> Context::create(const ContextDesc& desc) {
  auto invalid = [](const std::string& text) { return Status::error(ErrorCode::invalidArgument, text); };
  if (desc.instance == VK_NULL_HANDLE) return invalid("ContextDesc.instance is VK_NULL_HANDLE");
  if (desc.physicalDevice == VK_NULL_HANDLE) return invalid("ContextDesc.physicalDevice is VK_NULL_HANDLE");
  if (desc.device == VK_NULL_HANDLE) return invalid("ContextDesc.device is VK_NULL_HANDLE");
  if (desc.getInstanceProcAddr == nullptr)
    return invalid("ContextDesc.getInstanceProcAddr is null: glint loads every Vulkan function through it");
  if (desc.deviceCreateInfo == nullptr)
    return invalid("ContextDesc.deviceCreateInfo is null: glint checks the features the device was created with");
  if (desc.apiVersion < VK_API_VERSION_1_3)
    return missing("ContextDesc.apiVersion = " + versionString(desc.apiVersion) +
                   ": glint needs an instance created for Vulkan 1.3 or later");

  auto state = std::make_unique<detail::ContextState>();
  if (const char* name = detail::loadInstanceFunctions(state->vk, desc.getInstanceProcAddr, desc.instance))
    return missing(std::string("ContextDesc.getInstanceProcAddr returned null for ") + name);
  if (Status supported = checkSupport(state->vk, desc.physicalDevice, desc.queueFamilyIndex, &state->queueFlags);
      !supported)
    return Status::error(supported.code(), "ContextDesc: " + supported.message());

  const EnabledFeatures enabled = enabledFeatures(*desc.deviceCreateInfo);
  if (!enabled.synchronization2)
    return missing(
        "ContextDesc.deviceCreateInfo: synchronization2 is not enabled (VkPhysicalDeviceVulkan13Features::"
        "synchronization2; see glint::deviceRequirements())");
  if (!enabled.maintenance4)
    return missing(
        "ContextDesc.deviceCreateInfo: maintenance4 is not enabled (VkPhysicalDeviceVulkan13Features::"
        "maintenance4; see glint::deviceRequirements())");
  if (!enabled.shaderStorageImageExtendedFormats)
    return missing(
        "ContextDesc.deviceCreateInfo: shaderStorageImageExtendedFormats is not enabled "
        "(VkPhysicalDeviceFeatures; see glint::deviceRequirements())");

  if (const char* name = detail::loadDeviceFunctions(state->vk, desc.getInstanceProcAddr, desc.instance,
                                                     desc.getDeviceProcAddr, desc.device))
    return missing(std::string("could not load the device function ") + name);

  state->instance = desc.instance;
  state->physicalDevice = desc.physicalDevice;
  state->device = desc.device;
  state->queueFamilyIndex = desc.queueFamilyIndex;
  state->allocator = desc.allocator;
  state->pipelineCache = desc.pipelineCache;
  state->messageCallback = desc.messageCallback;
  state->messageUserData = desc.messageUserData;
  state->vk.vkGetPhysicalDeviceProperties(desc.physicalDevice, &state->properties);
  state->vk.vkGetPhysicalDeviceMemoryProperties(desc.physicalDevice, &state->memoryProperties);
  VkPhysicalDeviceVulkan13Properties properties13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_PROPERTIES};
  VkPhysicalDeviceProperties2 properties2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &properties13};
  state->vk.vkGetPhysicalDeviceProperties2(desc.physicalDevice, &properties2);
  state->maxBufferSize = properties13.maxBufferSize;
  return Context(std::move(state));
}

Context::Context(std::unique_ptr<detail::ContextState> state) : state_(std::move(state)) {}
Context::Context(Context&&) noexcept = default;
Context& Context::operator=(Context&&) noexcept = default;
Context::~Context() = default;

VkDevice Context::device() const { return state_->device; }
VkPhysicalDevice Context::physicalDevice() const { return state_->physicalDevice; }
uint32_t Context::queueFamilyIndex() const { return state_->queueFamilyIndex; }
const VkPhysicalDeviceLimits& Context::limits() const { return state_->properties.limits; }

const VkPhysicalDeviceProperties& Context::properties() const { return state_->properties; }

}  // namespace glint
