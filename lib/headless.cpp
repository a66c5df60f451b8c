#include <glint/headless.h>

#include <dlfcn.h>

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include "context_state.h"
#include "resources.h"
#include "sync.h"

namespace glint {

namespace {

// What the headless device calls beyond glint's own table: instance and device creation, queues,
// command buffers and fences.
#define GLINT_HEADLESS_GLOBAL_FUNCTIONS(X) \
  X(vkCreateInstance)                      \
  X(vkEnumerateInstanceLayerProperties)    \
  X(vkEnumerateInstanceExtensionProperties)

#define GLINT_HEADLESS_INSTANCE_FUNCTIONS(X) \
  X(vkDestroyInstance)                       \
  X(vkEnumeratePhysicalDevices)              \
  X(vkCreateDevice)                          \
  X(vkCreateDebugUtilsMessengerEXT)          \
  X(vkDestroyDebugUtilsMessengerEXT)

#define GLINT_HEADLESS_DEVICE_FUNCTIONS(X) \
  X(vkDestroyDevice)                       \
  X(vkGetDeviceQueue)                      \
  X(vkDeviceWaitIdle)                      \
  X(vkCreateCommandPool)                   \
  X(vkDestroyCommandPool)                  \
  X(vkResetCommandPool)                    \
  X(vkAllocateCommandBuffers)              \
  X(vkFreeCommandBuffers)                  \
  X(vkBeginCommandBuffer)                  \
  X(vkEndCommandBuffer)                    \
  X(vkQueueSubmit2)                        \
  X(vkCreateFence)                         \
  X(vkDestroyFence)                        \
  X(vkWaitForFences)                       \
  X(vkResetFences)

struct HeadlessFunctions {
#define GLINT_DECLARE(name) PFN_##name name = nullptr;
  GLINT_HEADLESS_GLOBAL_FUNCTIONS(GLINT_DECLARE)
  GLINT_HEADLESS_INSTANCE_FUNCTIONS(GLINT_DECLARE)
  GLINT_HEADLESS_DEVICE_FUNCTIONS(GLINT_DECLARE)
#undef GLINT_DECLARE
};

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

}  // namespace

struct HeadlessDevice::State {
  void* library = nullptr;
  PFN_vkGetInstanceProcAddr getInstanceProcAddr = nullptr;
  HeadlessFunctions fn;
  detail::VulkanFunctions vk;
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  VkPhysicalDevice physicalDevice = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  std::string driverInfo;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queueFamily = 0;
  VkQueue queue = VK_NULL_HANDLE;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  double timestampPeriodNs = 0;

  // Kept alive because ContextDesc points at them.
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  VkDeviceCreateInfo deviceInfo{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  ContextDesc contextDesc;
  std::optional<Context> context;

  MessageCallback validationCallback = nullptr;
  void* validationUserData = nullptr;
  std::atomic<uint32_t> messageCount{0};
  mutable std::mutex messageMutex;
  std::string lastMessage;

  ~State() {
    // create() may have failed between loading two of these functions: each is tested before use.
    if (device != VK_NULL_HANDLE && fn.vkDeviceWaitIdle != nullptr) fn.vkDeviceWaitIdle(device);
    context.reset();
    if (fence != VK_NULL_HANDLE && fn.vkDestroyFence != nullptr) fn.vkDestroyFence(device, fence, nullptr);
    if (commandPool != VK_NULL_HANDLE && fn.vkDestroyCommandPool != nullptr)
      fn.vkDestroyCommandPool(device, commandPool, nullptr);
    if (device != VK_NULL_HANDLE && fn.vkDestroyDevice != nullptr) fn.vkDestroyDevice(device, nullptr);
    if (messenger != VK_NULL_HANDLE && fn.vkDestroyDebugUtilsMessengerEXT != nullptr)
      fn.vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
    if (instance != VK_NULL_HANDLE && fn.vkDestroyInstance != nullptr) fn.vkDestroyInstance(instance, nullptr);
    if (library != nullptr) dlclose(library);
  }

  static VKAPI_ATTR VkBool32 VKAPI_CALL onMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                  VkDebugUtilsMessageTypeFlagsEXT,
                                                  const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<State*>(user);
    if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
    self->messageCount.fetch_add(1);
    const char* text = data->pMessage != nullptr ? data->pMessage : "(no message)";
    {
      std::lock_guard lock(self->messageMutex);
      self->lastMessage = text;
    }
    const MessageSeverity mapped = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? MessageSeverity::error
                                                                                             : MessageSeverity::warning;
    if (self->validationCallback != nullptr) {
      self->validationCallback(mapped, text, self->validationUserData);
    } else {
      std::fprintf(stderr, "validation %s: %s\n", mapped == MessageSeverity::error ? "error" : "warning", text);
    }
    return VK_FALSE;
  }
};

namespace {

using State = HeadlessDevice::State;

Status fail(const std::string& text) { return Status::error(ErrorCode::missingFeature, text); }

bool hasLayer(const HeadlessFunctions& fn, const char* name) {
  uint32_t count = 0;
  fn.vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  fn.vkEnumerateInstanceLayerProperties(&count, layers.data());
  for (const VkLayerProperties& layer : layers)
    if (std::strcmp(layer.layerName, name) == 0) return true;
  return false;
}

Status createInstance(State& s, const HeadlessDesc& desc) {
  s.library = dlopen("libvulkan.so.1", RTLD_NOW | RTLD_LOCAL);
  if (s.library == nullptr)
    return fail(std::string("cannot load the Vulkan loader libvulkan.so.1 (Debian: libvulkan1): ") + dlerror());
  s.getInstanceProcAddr = reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(s.library, "vkGetInstanceProcAddr"));
  if (s.getInstanceProcAddr == nullptr) return fail("libvulkan.so.1 has no vkGetInstanceProcAddr");
#define GLINT_LOAD(name)                                                                   \
  s.fn.name = reinterpret_cast<PFN_##name>(s.getInstanceProcAddr(VK_NULL_HANDLE, #name)); \
  if (s.fn.name == nullptr) return fail("the Vulkan loader has no " #name);
  GLINT_HEADLESS_GLOBAL_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD

  std::vector<const char*> layers;
  std::vector<const char*> extensions = desc.instanceExtensions;
  if (desc.validation) {
    if (!hasLayer(s.fn, "VK_LAYER_KHRONOS_validation"))
      return fail("validation was asked for but VK_LAYER_KHRONOS_validation is not installed "
                  "(Debian: vulkan-validationlayers)");
    layers.push_back("VK_LAYER_KHRONOS_validation");
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "glint headless";
  app.pEngineName = "glint";
  app.apiVersion = VK_API_VERSION_1_3;

  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = desc.synchronizationValidation ? 1 : 0;
  features.pEnabledValidationFeatures = enables;

  // The messenger is also chained here, so instance creation and destruction are covered.
  VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                          VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger.pfnUserCallback = &State::onMessage;
  messenger.pUserData = &s;
  features.pNext = &messenger;

  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = desc.validation ? &features : nullptr;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkResult result = detail::nullOnFailure(s.fn.vkCreateInstance(&info, nullptr, &s.instance), s.instance);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateInstance");

#define GLINT_LOAD(name)                                                                \
  s.fn.name = reinterpret_cast<PFN_##name>(s.getInstanceProcAddr(s.instance, #name)); \
  if (s.fn.name == nullptr && desc.validation) return fail("the instance has no " #name);
  GLINT_HEADLESS_INSTANCE_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD
  if (s.fn.vkEnumeratePhysicalDevices == nullptr || s.fn.vkCreateDevice == nullptr)
    return fail("the instance has no vkEnumeratePhysicalDevices or vkCreateDevice");
  if (const char* name = detail::loadInstanceFunctions(s.vk, s.getInstanceProcAddr, s.instance))
    return fail(std::string("the instance has no ") + name);

  if (desc.validation) {
    result = detail::nullOnFailure(s.fn.vkCreateDebugUtilsMessengerEXT(s.instance, &messenger, nullptr, &s.messenger),
                                   s.messenger);
    if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateDebugUtilsMessengerEXT");
  }
  return {};
}

// A queue family with compute (and graphics, when asked for).
int findQueueFamily(const State& s, VkPhysicalDevice device, bool graphics) {
  uint32_t count = 0;
  s.vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  s.vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  const VkQueueFlags wanted = VK_QUEUE_COMPUTE_BIT | (graphics ? VK_QUEUE_GRAPHICS_BIT : 0);
  for (uint32_t i = 0; i < count; ++i)
    if ((families[i].queueFlags & wanted) == wanted) return static_cast<int>(i);
  return -1;
}

Status pickPhysicalDevice(State& s, const HeadlessDesc& desc) {
  uint32_t count = 0;
  s.fn.vkEnumeratePhysicalDevices(s.instance, &count, nullptr);
  std::vector<VkPhysicalDevice> devices(count);
  s.fn.vkEnumeratePhysicalDevices(s.instance, &count, devices.data());
  if (count == 0) return fail("no Vulkan device found (Debian: mesa-vulkan-drivers provides lavapipe)");

  std::string selector = desc.device;
  const char* source = "HeadlessDesc.device";
  if (selector.empty()) {
    if (const char* env = std::getenv("GLINT_DEVICE"); env != nullptr && *env != '\0') {
      selector = env;
      source = "GLINT_DEVICE";
    }
  }
  std::vector<std::string> names;
  for (VkPhysicalDevice device : devices) {
    VkPhysicalDeviceProperties properties{};
    s.vk.vkGetPhysicalDeviceProperties(device, &properties);
    names.emplace_back(properties.deviceName);
  }
  int chosen = -1;
  if (selector.empty()) {
    for (uint32_t i = 0; i < count && chosen < 0; ++i)
      if (lower(names[i]).find("llvmpipe") != std::string::npos) chosen = static_cast<int>(i);
    if (chosen < 0) chosen = 0;
  } else if (std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const unsigned long index = std::strtoul(selector.c_str(), nullptr, 10);
    if (index >= count)
      return Status::error(ErrorCode::invalidArgument, std::string(source) + " = " + selector + ": there are only " +
                                                           std::to_string(count) + " devices");
    chosen = static_cast<int>(index);
  } else {
    for (uint32_t i = 0; i < count && chosen < 0; ++i)
      if (lower(names[i]).find(lower(selector)) != std::string::npos) chosen = static_cast<int>(i);
    if (chosen < 0) {
      std::string list;
      for (const std::string& name : names) list += (list.empty() ? "" : ", ") + ("'" + name + "'");
      return Status::error(ErrorCode::invalidArgument,
                           std::string(source) + " = '" + selector + "' matches no device; there are " + list);
    }
  }
  s.physicalDevice = devices[chosen];
  s.vk.vkGetPhysicalDeviceProperties(s.physicalDevice, &s.properties);
  const int family = findQueueFamily(s, s.physicalDevice, desc.graphics);
  if (family < 0) return fail(std::string("device '") + names[chosen] + "' has no suitable queue family");
  s.queueFamily = static_cast<uint32_t>(family);
  return checkPhysicalDevice(s.instance, s.physicalDevice, s.queueFamily, s.getInstanceProcAddr);
}

Status createDevice(State& s, const HeadlessDesc& desc) {
  const DeviceRequirements requirements = deviceRequirements();
  s.features.features = requirements.features;
  s.features13 = requirements.features13;
  s.features13.dynamicRendering = desc.graphics ? VK_TRUE : VK_FALSE;
  s.features.pNext = &s.features13;

  // Enable fillModeNonSolid etc. only when supported: examples may draw wireframes.
  VkPhysicalDeviceFeatures2 supported{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  s.vk.vkGetPhysicalDeviceFeatures2(s.physicalDevice, &supported);
  s.features.features.samplerAnisotropy = supported.features.samplerAnisotropy;
  s.features.features.fillModeNonSolid = supported.features.fillModeNonSolid;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = s.queueFamily;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;

  s.deviceInfo.pNext = &s.features;
  s.deviceInfo.queueCreateInfoCount = 1;
  s.deviceInfo.pQueueCreateInfos = &queue;
  std::vector<const char*> extensions = desc.deviceExtensions;
  for (uint32_t i = 0; i < requirements.extensionCount; ++i) extensions.push_back(requirements.extensions[i]);
  s.deviceInfo.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  s.deviceInfo.ppEnabledExtensionNames = extensions.data();
  VkResult result = detail::nullOnFailure(s.fn.vkCreateDevice(s.physicalDevice, &s.deviceInfo, nullptr, &s.device), s.device);
  s.deviceInfo.pQueueCreateInfos = nullptr;  // pointed at locals
  s.deviceInfo.queueCreateInfoCount = 0;
  s.deviceInfo.ppEnabledExtensionNames = nullptr;
  s.deviceInfo.enabledExtensionCount = 0;
  if (result != VK_SUCCESS) return Status::vulkan(result, std::string("vkCreateDevice(") + s.properties.deviceName + ")");

  auto getDeviceProcAddr = s.vk.vkGetDeviceProcAddr;
#define GLINT_LOAD(name)                                                          \
  s.fn.name = reinterpret_cast<PFN_##name>(getDeviceProcAddr(s.device, #name)); \
  if (s.fn.name == nullptr) return fail("the device has no " #name);
  GLINT_HEADLESS_DEVICE_FUNCTIONS(GLINT_LOAD)
#undef GLINT_LOAD
  if (const char* name =
          detail::loadDeviceFunctions(s.vk, s.getInstanceProcAddr, s.instance, getDeviceProcAddr, s.device))
    return fail(std::string("the device has no ") + name);

  s.fn.vkGetDeviceQueue(s.device, s.queueFamily, 0, &s.queue);

  VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  pool.queueFamilyIndex = s.queueFamily;
  result = detail::nullOnFailure(s.fn.vkCreateCommandPool(s.device, &pool, nullptr, &s.commandPool), s.commandPool);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateCommandPool");
  VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  result = detail::nullOnFailure(s.fn.vkCreateFence(s.device, &fence, nullptr, &s.fence), s.fence);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateFence");

  uint32_t familyCount = 0;
  s.vk.vkGetPhysicalDeviceQueueFamilyProperties(s.physicalDevice, &familyCount, nullptr);
  std::vector<VkQueueFamilyProperties> families(familyCount);
  s.vk.vkGetPhysicalDeviceQueueFamilyProperties(s.physicalDevice, &familyCount, families.data());
  if (families[s.queueFamily].timestampValidBits > 0) s.timestampPeriodNs = s.properties.limits.timestampPeriod;
  return {};
}

}  // namespace

Result<HeadlessDevice> HeadlessDevice::create(const HeadlessDesc& desc) {
  auto s = std::make_unique<State>();
  s->validationCallback = desc.validationCallback;
  s->validationUserData = desc.validationUserData;
  if (Status status = createInstance(*s, desc); !status) return status;
  if (Status status = pickPhysicalDevice(*s, desc); !status) return status;
  if (Status status = createDevice(*s, desc); !status) return status;

  s->driverInfo = std::string(s->properties.deviceName) + ", driver " + detail::versionString(s->properties.driverVersion) +
                  ", Vulkan " + detail::versionString(s->properties.apiVersion);

  ContextDesc& c = s->contextDesc;
  c.instance = s->instance;
  c.physicalDevice = s->physicalDevice;
  c.device = s->device;
  c.queueFamilyIndex = s->queueFamily;
  c.apiVersion = VK_API_VERSION_1_3;
  c.deviceCreateInfo = &s->deviceInfo;
  c.getInstanceProcAddr = s->getInstanceProcAddr;
  c.getDeviceProcAddr = s->vk.vkGetDeviceProcAddr;
  if (desc.adjustContextDesc) desc.adjustContextDesc(c);
  Result<Context> context = Context::create(c);
  if (!context) return context.status();
  s->context.emplace(std::move(context).value());
  return HeadlessDevice(std::move(s));
}

HeadlessDevice::HeadlessDevice(std::unique_ptr<State> state) : state_(std::move(state)) {}
HeadlessDevice::HeadlessDevice(HeadlessDevice&&) noexcept = default;
HeadlessDevice& HeadlessDevice::operator=(HeadlessDevice&&) noexcept = default;
HeadlessDevice::~HeadlessDevice() = default;

VkInstance HeadlessDevice::instance() const { return state_->instance; }
VkPhysicalDevice HeadlessDevice::physicalDevice() const { return state_->physicalDevice; }
VkDevice HeadlessDevice::device() const { return state_->device; }
VkQueue HeadlessDevice::queue() const { return state_->queue; }
uint32_t HeadlessDevice::queueFamilyIndex() const { return state_->queueFamily; }
PFN_vkGetInstanceProcAddr HeadlessDevice::getInstanceProcAddr() const { return state_->getInstanceProcAddr; }
PFN_vkGetDeviceProcAddr HeadlessDevice::getDeviceProcAddr() const { return state_->vk.vkGetDeviceProcAddr; }
const VkPhysicalDeviceProperties& HeadlessDevice::properties() const { return state_->properties; }
std::string HeadlessDevice::deviceName() const { return state_->properties.deviceName; }
std::string HeadlessDevice::driverInfo() const { return state_->driverInfo; }
bool HeadlessDevice::isLavapipe() const { return lower(deviceName()).find("llvmpipe") != std::string::npos; }
const ContextDesc& HeadlessDevice::contextDesc() const { return state_->contextDesc; }
Context& HeadlessDevice::context() { return *state_->context; }
double HeadlessDevice::timestampPeriodNs() const { return state_->timestampPeriodNs; }

uint32_t HeadlessDevice::validationMessageCount() const { return state_->messageCount.load(); }
std::string HeadlessDevice::lastValidationMessage() const {
  std::lock_guard lock(state_->messageMutex);
  return state_->lastMessage;
}
void HeadlessDevice::resetValidationMessageCount() { state_->messageCount.store(0); }

Status HeadlessDevice::submit(const std::function<void(VkCommandBuffer)>& record) {
  State& s = *state_;
  VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  allocate.commandPool = s.commandPool;
  allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  allocate.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkResult result = s.fn.vkAllocateCommandBuffers(s.device, &allocate, &cmd);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkAllocateCommandBuffers");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  s.fn.vkBeginCommandBuffer(cmd, &begin);
  record(cmd);
  result = s.fn.vkEndCommandBuffer(cmd);
  if (result == VK_SUCCESS) {
    VkCommandBufferSubmitInfo commandInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    commandInfo.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &commandInfo;
    result = s.fn.vkQueueSubmit2(s.queue, 1, &submit, s.fence);
    if (result == VK_SUCCESS) result = s.fn.vkWaitForFences(s.device, 1, &s.fence, VK_TRUE, UINT64_MAX);
    s.fn.vkResetFences(s.device, 1, &s.fence);
  }
  // Resetting the pool only resets its command buffers: each one is freed, or every submit would leave
  // one more behind in the pool for as long as the device lives.
  s.fn.vkFreeCommandBuffers(s.device, s.commandPool, 1, &cmd);
  s.fn.vkResetCommandPool(s.device, s.commandPool, 0);
  if (result != VK_SUCCESS) return Status::vulkan(result, "submitting a one-shot command buffer");
  return {};
}

namespace {

Status checkRegion(const ImageRegion& region, VkDeviceSize& bytes) {
  const uint32_t texel = detail::bytesPerTexel(region.format);
  if (region.image == VK_NULL_HANDLE)
    return Status::error(ErrorCode::invalidArgument, "ImageRegion.image is VK_NULL_HANDLE");
  if (texel == 0)
    return Status::error(ErrorCode::unsupportedFormat,
                         "ImageRegion.format = " + std::to_string(region.format) + ": not a format glint transfers");
  if (region.width == 0 || region.height == 0)
    return Status::error(ErrorCode::invalidArgument, "ImageRegion: width and height must not be 0");
  bytes = VkDeviceSize(region.width) * region.height * texel;
  return {};
}

}  // namespace

Result<std::vector<std::byte>> HeadlessDevice::readImage(const ImageRegion& region) {
  VkDeviceSize bytes = 0;
  if (Status status = checkRegion(region, bytes); !status) return status;
  detail::ContextState& c = context().state();
  Result<detail::GpuBuffer> staging =
      detail::createBuffer(c, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, detail::MemoryUse::hostVisible, "read-back buffer");
  if (!staging) return staging.status();
  const VkImageSubresourceRange range = detail::colorRange(region.mipLevel, 1, region.arrayLayer, 1);
  Status status = submit([&](VkCommandBuffer cmd) {
    detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(region.image, region.state, kTransferSource, range)});
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, region.mipLevel, region.arrayLayer, 1};
    copy.imageExtent = {region.width, region.height, 1};
    c.vk.vkCmdCopyImageToBuffer(cmd, region.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging->buffer, 1, &copy);
    const VkMemoryBarrier2 toHost = detail::memoryBarrier(VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                          VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    const VkImageMemoryBarrier2 back = detail::imageBarrier(region.image, kTransferSource, region.state, range);
    detail::pipelineBarrier(c.vk, cmd, std::span(&back, 1), std::span(&toHost, 1));
  });
  std::vector<std::byte> out;
  if (status) {
    out.resize(bytes);
    std::memcpy(out.data(), staging->mapped, bytes);
  }
  detail::destroy(c, staging.value());
  if (!status) return status;
  return out;
}

namespace {

enum class Channel { half, single, unorm8 };
struct FloatLayout {
  Channel channel;
  uint32_t channels;
};

bool floatLayout(VkFormat format, FloatLayout& layout) {
  switch (format) {
    case VK_FORMAT_R16_SFLOAT: layout = {Channel::half, 1}; return true;
    case VK_FORMAT_R16G16_SFLOAT: layout = {Channel::half, 2}; return true;
    case VK_FORMAT_R16G16B16A16_SFLOAT: layout = {Channel::half, 4}; return true;
    case VK_FORMAT_R32_SFLOAT: layout = {Channel::single, 1}; return true;
    case VK_FORMAT_R32G32_SFLOAT: layout = {Channel::single, 2}; return true;
    case VK_FORMAT_R32G32B32A32_SFLOAT: layout = {Channel::single, 4}; return true;
    case VK_FORMAT_R8_UNORM: layout = {Channel::unorm8, 1}; return true;
    case VK_FORMAT_R8G8_UNORM: layout = {Channel::unorm8, 2}; return true;
    case VK_FORMAT_R8G8B8A8_UNORM: layout = {Channel::unorm8, 4}; return true;
    default: return false;
  }
}

}  // namespace

Result<std::vector<float>> HeadlessDevice::readImageFloats(const ImageRegion& region) {
  FloatLayout layout{};
  if (!floatLayout(region.format, layout))
    return Status::error(ErrorCode::invalidArgument,
                  "ImageRegion.format = " + std::to_string(int(region.format)) +
                      ": readImageFloats decodes only 16- and 32-bit float and 8-bit UNORM formats");
  Result<std::vector<std::byte>> bytes = readImage(region);
  if (!bytes) return bytes.status();
  const size_t count = size_t(region.width) * region.height * layout.channels;
  std::vector<float> values(count);
  const std::byte* data = bytes->data();
  for (size_t i = 0; i < count; ++i) {
    switch (layout.channel) {
      case Channel::half: {
        uint16_t half;
        std::memcpy(&half, data + 2 * i, 2);
        values[i] = glm::unpackHalf1x16(half);
        break;
      }
      case Channel::single: std::memcpy(&values[i], data + 4 * i, 4); break;
      case Channel::unorm8: values[i] = float(std::to_integer<uint8_t>(data[i])) / 255.0f; break;
    }
  }
  return values;
}

Status HeadlessDevice::writeImage(const ImageRegion& region, std::span<const std::byte> texels,
                                  const ImageState& after) {
  VkDeviceSize bytes = 0;
  if (Status status = checkRegion(region, bytes); !status) return status;
  if (texels.size() != bytes)
    return Status::error(ErrorCode::invalidArgument, "writeImage: " + std::to_string(texels.size()) +
                                                         " bytes given for a region of " + std::to_string(bytes));
  detail::ContextState& c = context().state();
  Result<detail::GpuBuffer> staging =
      detail::createBuffer(c, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, detail::MemoryUse::hostVisible, "upload buffer");
  if (!staging) return staging.status();
  std::memcpy(staging->mapped, texels.data(), bytes);
  const VkImageSubresourceRange range = detail::colorRange(region.mipLevel, 1, region.arrayLayer, 1);
  const ImageState transferDestination{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                                       VK_ACCESS_2_TRANSFER_WRITE_BIT};
  Status status = submit([&](VkCommandBuffer cmd) {
    detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(region.image, region.state, transferDestination, range)});
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, region.mipLevel, region.arrayLayer, 1};
    copy.imageExtent = {region.width, region.height, 1};
    c.vk.vkCmdCopyBufferToImage(cmd, staging->buffer, region.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
    detail::pipelineBarrier(c.vk, cmd, {detail::imageBarrier(region.image, transferDestination, after, range)});
  });
  detail::destroy(c, staging.value());
  return status;
}

}  // namespace glint
