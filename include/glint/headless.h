// glint/headless.h: a ready Vulkan device for tools, examples and tests (not for engines, which bring
// their own).
//
// It loads the Vulkan loader at run time (libvulkan.so.1), so glint still never links it; creates an
// instance (optionally with the Khronos validation layer and synchronization validation, counting every
// warning and error it reports), picks a device (lavapipe by default; HeadlessDesc::device or the
// GLINT_DEVICE environment variable choose another by index or by part of its name), creates it with
// what glint needs, and a glint Context on it. It also offers a one-shot submit and image transfers.
#pragma once

#include <glint/context.h>
#include <glint/image_state.h>
#include <glint/status.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace glint {

struct HeadlessDesc {
  // The Khronos validation layer (an error if it is not installed), with synchronization validation.
  bool validation = false;
  bool synchronizationValidation = true;
  // Which device: an index into vkEnumeratePhysicalDevices or part of a device name ("llvmpipe",
  // "NVIDIA"). Empty: the GLINT_DEVICE environment variable, else lavapipe, else the first device.
  std::string device;
  // A queue family with graphics as well as compute, and dynamic rendering enabled (for examples that draw).
  bool graphics = true;
  // Extra extensions (e.g. the surface and swapchain extensions a windowed viewer needs).
  std::vector<const char*> instanceExtensions;
  std::vector<const char*> deviceExtensions;
  // Receives every validation message (after counting it). Null: messages go to stderr.
  MessageCallback validationCallback = nullptr;
  void* validationUserData = nullptr;
  // Called with the ContextDesc just before glint's Context is created on this device. Tests replace its
  // allocator and entry points here with ones that count, or fail, what glint creates: its objects and
  // the staging buffers of readImage and writeImage. The device's own instance, device, command pool
  // and fence never go through them.
  std::function<void(ContextDesc&)> adjustContextDesc;
};

// Where an image to transfer is, and how to find it there.
struct ImageRegion {
  VkImage image = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;  // uncompressed color format
  uint32_t width = 0;                     // of the mip level below
  uint32_t height = 0;
  uint32_t mipLevel = 0;
  uint32_t arrayLayer = 0;
  // Its state before the transfer; readImage leaves it in the same state afterwards.
  ImageState state;
};

class HeadlessDevice {
 public:
  static Result<HeadlessDevice> create(const HeadlessDesc& desc = {});

  HeadlessDevice(HeadlessDevice&&) noexcept;
  HeadlessDevice& operator=(HeadlessDevice&&) noexcept;
  HeadlessDevice(const HeadlessDevice&) = delete;
  HeadlessDevice& operator=(const HeadlessDevice&) = delete;
  ~HeadlessDevice();  // waits for the device to be idle

  VkInstance instance() const;
  VkPhysicalDevice physicalDevice() const;
  VkDevice device() const;
  VkQueue queue() const;
  uint32_t queueFamilyIndex() const;
  PFN_vkGetInstanceProcAddr getInstanceProcAddr() const;
  PFN_vkGetDeviceProcAddr getDeviceProcAddr() const;
  const VkPhysicalDeviceProperties& properties() const;
  std::string deviceName() const;
  std::string driverInfo() const;  // device name, driver version and Vulkan version
  bool isLavapipe() const;

  // The ContextDesc this device was made with, and a Context created from it.
  const ContextDesc& contextDesc() const;
  Context& context();

  // Validation warnings and errors seen since creation or the last reset.
  uint32_t validationMessageCount() const;
  std::string lastValidationMessage() const;
  void resetValidationMessageCount();

  // Records with `record` into a fresh primary command buffer, submits it, and waits for it.
  Status submit(const std::function<void(VkCommandBuffer)>& record);

  // Copies one level/layer of an image to the host (tightly packed rows).
  Result<std::vector<std::byte>> readImage(const ImageRegion& region);
  // readImage decoded to floats, channel by channel (so R16F gives one float a texel, RGBA16F four):
  // 16- and 32-bit float formats exactly, 8-bit UNORM formats as value / 255. Other formats are refused.
  Result<std::vector<float>> readImageFloats(const ImageRegion& region);
  // Copies host texels (tightly packed rows) into one level/layer of an image and leaves it in `after`.
  Status writeImage(const ImageRegion& region, std::span<const std::byte> texels, const ImageState& after);

  // Nanoseconds per timestamp tick on the queue, 0 when the queue has no timestamps.
  double timestampPeriodNs() const;

  struct State;

 private:
  explicit HeadlessDevice(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace glint
