// glint/context.h: glint on the engine's own Vulkan device ("bring your own device").
//
// The engine creates its instance and device as it always does, enabling what deviceRequirements()
// asks for, then hands them to Context::create. glint loads its own function table through the
// vkGetInstanceProcAddr (and optionally vkGetDeviceProcAddr) it is given, by core Vulkan 1.3 names; it
// never calls a global vk* function and never links the Vulkan loader, so engines built with volk or
// VK_NO_PROTOTYPES work unchanged (glint/volk.h fills a ContextDesc from volk).
//
// A Context holds no queue and submits nothing: every glint object records into a command buffer that
// the engine owns and submits. Every object created from a Context must be destroyed before it.
// Thread safety: a Context may be used from several threads at once; each object created from it is
// externally synchronized (record one object from one thread at a time).
#pragma once

#include <glint/status.h>
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>

namespace glint {

enum class MessageSeverity { info, warning, error };

// Called for glint's own diagnostics: today WaveSim's (its step rate raised for stability, k above 0.49
// without damping, a frame that needed more than maxStepsPerFrame steps). Never for errors that are also
// returned as a Status. May be called from any thread that calls into glint.
using MessageCallback = void (*)(MessageSeverity severity, const char* message, void* userData);

// What glint needs of a device. Enable at least these when you create yours.
struct DeviceRequirements {
  uint32_t apiVersion = VK_API_VERSION_1_3;
  // Vulkan 1.0 features: shaderStorageImageExtendedFormats (R16F storage images for the LUT).
  VkPhysicalDeviceFeatures features{};
  // Vulkan 1.3 features: synchronization2 (every barrier glint records is a sync2 barrier) and
  // maintenance4 (glint's compute shaders declare their workgroup size with LocalSizeId).
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  // A limit: VkPhysicalDeviceLimits::maxComputeWorkGroupInvocations of at least this many (glint's
  // compute passes run 16 x 16 workgroups; Vulkan guarantees only 128).
  uint32_t minComputeWorkGroupInvocations = 256;
  // Device extensions: none today. The pointer stays valid for the life of the program.
  uint32_t extensionCount = 0;
  const char* const* extensions = nullptr;
};

DeviceRequirements deviceRequirements();

// Checks before device creation whether a physical device can run glint: its API version, the features
// of deviceRequirements() and the queue family's compute support. Formats are not checked here: each
// object checks the formats it uses when it is created. The message names the first thing missing.
Status checkPhysicalDevice(VkInstance instance, VkPhysicalDevice physicalDevice, uint32_t queueFamilyIndex,
                           PFN_vkGetInstanceProcAddr getInstanceProcAddr);

struct ContextDesc {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  // The family of the queue(s) that will run glint's command buffers: it needs compute. glint's images
  // are VK_SHARING_MODE_EXCLUSIVE and its barriers do no queue-family ownership transfer, so the
  // engine's passes that use them run on this family too. The default hand-over states
  // (kSampledByVertexAndFragment) name graphics stages, which only a family with graphics may wait on:
  // with a compute-only family, hand glint states that name compute stages (kSampledByCompute). glint
  // refuses, by name, a state that names graphics stages there, and a WaveSim blend target (it waits
  // for the engine's draws).
  uint32_t queueFamilyIndex = 0;
  // The API version the instance was created with (VkApplicationInfo::apiVersion): at least 1.3.
  uint32_t apiVersion = 0;
  // The create info the device was made with, so glint can check what was enabled. Only read during
  // Context::create (pEnabledFeatures, and VkPhysicalDeviceFeatures2 / Vulkan13Features /
  // Synchronization2Features / Maintenance4Features in its pNext chain).
  const VkDeviceCreateInfo* deviceCreateInfo = nullptr;
  // Required. Every function glint uses is loaded through it (and through getDeviceProcAddr if given,
  // which skips the loader's trampolines).
  PFN_vkGetInstanceProcAddr getInstanceProcAddr = nullptr;
  PFN_vkGetDeviceProcAddr getDeviceProcAddr = nullptr;
  // Optional: passed to every vkCreate*/vkAllocate*/vkDestroy*/vkFree* glint calls.
  const VkAllocationCallbacks* allocator = nullptr;
  // Optional: used for every pipeline glint creates, from whichever thread creates a glint object, so
  // not one created with VK_PIPELINE_CACHE_CREATE_EXTERNALLY_SYNCHRONIZED_BIT unless the engine creates
  // glint objects (and its own pipelines from that cache) on one thread at a time.
  VkPipelineCache pipelineCache = VK_NULL_HANDLE;
  // Optional: glint's own diagnostics.
  MessageCallback messageCallback = nullptr;
  void* messageUserData = nullptr;
};

namespace detail {
struct ContextState;
}

class Context {
 public:
  // Checks the description's handles and apiVersion, loads the instance functions through
  // getInstanceProcAddr, checks the physical device and the queue family as checkPhysicalDevice does and
  // the features enabled in deviceCreateInfo, and only then loads the device functions. On failure
  // nothing is left behind.
  static Result<Context> create(const ContextDesc& desc);

  Context(Context&&) noexcept;
  Context& operator=(Context&&) noexcept;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  VkDevice device() const;
  VkPhysicalDevice physicalDevice() const;
  uint32_t queueFamilyIndex() const;
  // VkPhysicalDeviceLimits of the device, for sizes glint accepts (maxImageDimension2D, ...).
  const VkPhysicalDeviceLimits& limits() const;
  // The device's VkPhysicalDeviceProperties (its type, name and limits), as glint's choices read them.
  const VkPhysicalDeviceProperties& properties() const;

  // For glint's own objects.
  detail::ContextState& state() const { return *state_; }

 private:
  explicit Context(std::unique_ptr<detail::ContextState> state);
  std::unique_ptr<detail::ContextState> state_;
};

}  // namespace glint
