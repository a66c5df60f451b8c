// glint driven from a host that loads Vulkan with volk, as many engines do: the host creates its own
// instance and device, fills a ContextDesc with glint/volk.h, and records glint work into its own
// command buffer.
#include <volk.h>

#include <glint/context.h>
#include <glint/volk.h>

#include <cstdio>
#include <cstring>
#include <vector>

#include "gpu.h"
#include "self_test_kernel.h"
#include "sync.h"

using namespace glint;

namespace {

uint32_t g_messages = 0;

VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                         VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                         void*) {
  if (severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    ++g_messages;
    std::fprintf(stderr, "validation (volk host): %s\n", data->pMessage);
  }
  return VK_FALSE;
}

struct VolkHost {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  uint32_t family = 0;

  VolkHost() {
    REQUIRE(volkInitialize() == VK_SUCCESS);
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    const char* layers[] = {"VK_LAYER_KHRONOS_validation"};
    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = &features;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = layers;
    info.enabledExtensionCount = 2;
    info.ppEnabledExtensionNames = extensions;
    REQUIRE(vkCreateInstance(&info, nullptr, &instance) == VK_SUCCESS);
    volkLoadInstance(instance);
    VkDebugUtilsMessengerCreateInfoEXT messengerInfo{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messengerInfo.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType =
        VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    messengerInfo.pfnUserCallback = &onMessage;
    REQUIRE(vkCreateDebugUtilsMessengerEXT(instance, &messengerInfo, nullptr, &messenger) == VK_SUCCESS);

    uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    REQUIRE(count > 0);
    physicalDevice = devices[0];
    for (VkPhysicalDevice device : devices) {
      VkPhysicalDeviceProperties properties;
      vkGetPhysicalDeviceProperties(device, &properties);
      if (std::strstr(properties.deviceName, "llvmpipe") != nullptr) physicalDevice = device;
    }
  }

  ~VolkHost() {
    vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
    vkDestroyInstance(instance, nullptr);
  }

  VkDevice createDevice(const VkDeviceCreateInfo& info) {
    VkDevice device = VK_NULL_HANDLE;
    REQUIRE(vkCreateDevice(physicalDevice, &info, nullptr, &device) == VK_SUCCESS);
    return device;
  }
};

}  // namespace

TEST_CASE("a volk host drives glint on its own device and command buffer", "[context][volk]") {
  VolkHost host;
  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queueInfo.queueFamilyIndex = host.family;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  SECTION("a device created without glint's features is refused with a clear error") {
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    VkDevice device = host.createDevice(info);
    Result<Context> context = Context::create(
        contextDescFromVolk(host.instance, host.physicalDevice, device, host.family, VK_API_VERSION_1_3, &info));
    CHECK(context.status().code() == ErrorCode::missingFeature);
    CHECK(context.message().find("synchronization2") != std::string::npos);
    vkDestroyDevice(device, nullptr);
  }

  SECTION("with the requirements enabled, glint records into the host's command buffer") {
    DeviceRequirements requirements = deviceRequirements();
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &requirements.features13};
    features.features = requirements.features;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queueInfo;
    VkDevice device = host.createDevice(info);
    volkLoadDevice(device);
    {
      Result<Context> context = Context::create(
          contextDescFromVolk(host.instance, host.physicalDevice, device, host.family, VK_API_VERSION_1_3, &info));
      GLINT_REQUIRE_OK(context);
      Result<test::SelfTestKernel> kernel = test::SelfTestKernel::create(context->state());
      GLINT_REQUIRE_OK(kernel);

      const VkDeviceSize bytes = test::SelfTestKernel::kWidth * test::SelfTestKernel::kHeight * sizeof(float);
      Result<detail::GpuBuffer> readback = detail::createBuffer(context->state(), bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                                                detail::MemoryUse::hostVisible, "read-back");
      GLINT_REQUIRE_OK(readback);

      VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
      poolInfo.queueFamilyIndex = host.family;
      VkCommandPool pool = VK_NULL_HANDLE;
      REQUIRE(vkCreateCommandPool(device, &poolInfo, nullptr, &pool) == VK_SUCCESS);
      VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      allocate.commandPool = pool;
      allocate.commandBufferCount = 1;
      VkCommandBuffer cmd = VK_NULL_HANDLE;
      REQUIRE(vkAllocateCommandBuffers(device, &allocate, &cmd) == VK_SUCCESS);
      VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      vkBeginCommandBuffer(cmd, &begin);
      kernel->record(cmd);
      VkBufferImageCopy copy{};
      copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      copy.imageExtent = {test::SelfTestKernel::kWidth, test::SelfTestKernel::kHeight, 1};
      vkCmdCopyImageToBuffer(cmd, kernel->image().image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback->buffer, 1, &copy);
      const VkMemoryBarrier2 toHost = detail::memoryBarrier(VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                            VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
      VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
      dependency.memoryBarrierCount = 1;
      dependency.pMemoryBarriers = &toHost;
      vkCmdPipelineBarrier2(cmd, &dependency);
      vkEndCommandBuffer(cmd);

      VkQueue queue = VK_NULL_HANDLE;
      vkGetDeviceQueue(device, host.family, 0, &queue);
      VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
      submit.commandBufferCount = 1;
      submit.pCommandBuffers = &cmd;
      REQUIRE(vkQueueSubmit(queue, 1, &submit, VK_NULL_HANDLE) == VK_SUCCESS);
      REQUIRE(vkQueueWaitIdle(queue) == VK_SUCCESS);

      std::vector<float> texels(bytes / sizeof(float));
      std::memcpy(texels.data(), readback->mapped, bytes);
      CHECK(test::SelfTestKernel::countMismatches(texels) == 0);
      vkDestroyCommandPool(device, pool, nullptr);
      detail::destroy(context->state(), readback.value());
    }
    vkDestroyDevice(device, nullptr);
  }
  CHECK(g_messages == 0);
}
