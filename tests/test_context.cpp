#include <glint/context.h>
#include <glint/headless.h>

#include <cstring>
#include <vector>

#include "gpu.h"
#include "self_test_kernel.h"

using namespace glint;

TEST_CASE("the headless device picks lavapipe and carries a working context", "[context]") {
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  INFO(device.driverInfo());
  if (std::getenv("GLINT_DEVICE") == nullptr) CHECK(device.isLavapipe());
  Context& context = test::context();
  CHECK(context.device() == device.device());
  CHECK(context.physicalDevice() == device.physicalDevice());
  CHECK(context.limits().maxImageDimension2D >= 4096);
  CHECK(device.timestampPeriodNs() > 0);
}

TEST_CASE("an embedded compute shader runs and writes what the host expects", "[context]") {
  test::GpuTest gpu;
  Result<test::SelfTestKernel> kernel = test::SelfTestKernel::create(test::context().state());
  GLINT_REQUIRE_OK(kernel);
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { kernel->record(cmd); }));
  const ImageRegion region = kernel->region(kTransferSource);
  Result<std::vector<std::byte>> bytes = test::device().readImage(region);
  GLINT_REQUIRE_OK(bytes);
  std::vector<float> texels(bytes->size() / sizeof(float));
  std::memcpy(texels.data(), bytes->data(), bytes->size());
  CHECK(test::SelfTestKernel::countMismatches(texels) == 0);
}

TEST_CASE("context creation names the field that is wrong", "[context][errors]") {
  test::GpuTest gpu;
  const ContextDesc good = test::device().contextDesc();

  auto expectError = [](const ContextDesc& desc, ErrorCode code, const char* fragment) {
    Result<Context> context = Context::create(desc);
    REQUIRE_FALSE(context.ok());
    CHECK(context.status().code() == code);
    INFO(context.message());
    CHECK(context.message().find(fragment) != std::string::npos);
  };

  ContextDesc desc = good;
  desc.instance = VK_NULL_HANDLE;
  expectError(desc, ErrorCode::invalidArgument, "ContextDesc.instance");
  desc = good;
  desc.device = VK_NULL_HANDLE;
  expectError(desc, ErrorCode::invalidArgument, "ContextDesc.device");
  desc = good;
  desc.getInstanceProcAddr = nullptr;
  expectError(desc, ErrorCode::invalidArgument, "getInstanceProcAddr");
  desc = good;
  desc.apiVersion = VK_API_VERSION_1_2;
  expectError(desc, ErrorCode::missingFeature, "1.2.0");
  desc = good;
  desc.queueFamilyIndex = 99;
  expectError(desc, ErrorCode::invalidArgument, "queueFamilyIndex = 99");
  desc = good;
  desc.deviceCreateInfo = nullptr;
  expectError(desc, ErrorCode::invalidArgument, "deviceCreateInfo");

  // The device really has these features, but the create info says they were not enabled.
  VkDeviceCreateInfo bare{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  desc = good;
  desc.deviceCreateInfo = &bare;
  expectError(desc, ErrorCode::missingFeature, "synchronization2");
  VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  features13.synchronization2 = VK_TRUE;
  bare.pNext = &features13;
  expectError(desc, ErrorCode::missingFeature, "maintenance4");
  features13.maintenance4 = VK_TRUE;
  expectError(desc, ErrorCode::missingFeature, "shaderStorageImageExtendedFormats");
}

namespace {

// The real loader's entry point with vkGetPhysicalDeviceProperties replaced by one that reports at most
// gLimitedInvocations invocations per compute workgroup: a device below glint's limit, on lavapipe.
PFN_vkGetInstanceProcAddr gRealGetInstanceProcAddr = nullptr;
PFN_vkGetPhysicalDeviceProperties gRealGetProperties = nullptr;
uint32_t gLimitedInvocations = 0;

VKAPI_ATTR void VKAPI_CALL limitedProperties(VkPhysicalDevice physicalDevice, VkPhysicalDeviceProperties* properties) {
  gRealGetProperties(physicalDevice, properties);
  properties->limits.maxComputeWorkGroupInvocations = gLimitedInvocations;
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL limitedGetInstanceProcAddr(VkInstance instance, const char* name) {
  if (std::strcmp(name, "vkGetPhysicalDeviceProperties") == 0) {
    gRealGetProperties = reinterpret_cast<PFN_vkGetPhysicalDeviceProperties>(gRealGetInstanceProcAddr(instance, name));
    return reinterpret_cast<PFN_vkVoidFunction>(&limitedProperties);
  }
  return gRealGetInstanceProcAddr(instance, name);
}

}  // namespace

TEST_CASE("the requirements query lists what glint needs", "[context]") {
  const DeviceRequirements requirements = deviceRequirements();
  CHECK(requirements.apiVersion >= VK_API_VERSION_1_3);
  CHECK(requirements.features13.synchronization2 == VK_TRUE);
  CHECK(requirements.features13.maintenance4 == VK_TRUE);
  CHECK(requirements.features.shaderStorageImageExtendedFormats == VK_TRUE);
  CHECK(requirements.minComputeWorkGroupInvocations == 256);
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  CHECK(checkPhysicalDevice(device.instance(), device.physicalDevice(), device.queueFamilyIndex(),
                            device.getInstanceProcAddr())
            .ok());
  const Status wrongFamily =
      checkPhysicalDevice(device.instance(), device.physicalDevice(), 42, device.getInstanceProcAddr());
  CHECK(wrongFamily.code() == ErrorCode::invalidArgument);
  CHECK(wrongFamily.message().find("42") != std::string::npos);

  // The same device reporting Vulkan's minimum of 128 invocations: refused, naming the limit and both
  // numbers; at exactly 256 it passes.
  gRealGetInstanceProcAddr = device.getInstanceProcAddr();
  gLimitedInvocations = 128;
  const Status limited = checkPhysicalDevice(device.instance(), device.physicalDevice(), device.queueFamilyIndex(),
                                             &limitedGetInstanceProcAddr);
  CHECK(limited.code() == ErrorCode::missingFeature);
  CHECK(limited.message().find("maxComputeWorkGroupInvocations = 128") != std::string::npos);
  CHECK(limited.message().find("256") != std::string::npos);
  gLimitedInvocations = 256;
  CHECK(checkPhysicalDevice(device.instance(), device.physicalDevice(), device.queueFamilyIndex(),
                            &limitedGetInstanceProcAddr)
            .ok());
}

TEST_CASE("a device selector that matches nothing is an error that lists the devices", "[context][errors]") {
  HeadlessDesc desc;
  desc.device = "no-such-gpu";
  Result<HeadlessDevice> device = HeadlessDevice::create(desc);
  REQUIRE_FALSE(device.ok());
  INFO(device.message());
  CHECK(device.message().find("no-such-gpu") != std::string::npos);
  CHECK(device.message().find("llvmpipe") != std::string::npos);
  desc.device = "57";
  Result<HeadlessDevice> byIndex = HeadlessDevice::create(desc);
  REQUIRE_FALSE(byIndex.ok());
  CHECK(byIndex.message().find("57") != std::string::npos);
}

TEST_CASE("image transfers round-trip and refuse a wrong size", "[context]") {
  test::GpuTest gpu;
  Result<test::SelfTestKernel> kernel = test::SelfTestKernel::create(test::context().state());
  GLINT_REQUIRE_OK(kernel);
  ImageRegion region = kernel->region();
  std::vector<float> texels(region.width * region.height);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = float(i) * 0.25f - 7.0f;
  GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(texels)), kTransferSource));
  region.state = kTransferSource;
  Result<std::vector<std::byte>> bytes = test::device().readImage(region);
  GLINT_REQUIRE_OK(bytes);
  REQUIRE(bytes->size() == texels.size() * sizeof(float));
  CHECK(std::memcmp(bytes->data(), texels.data(), bytes->size()) == 0);
  Result<std::vector<float>> floats = test::device().readImageFloats(region);
  GLINT_REQUIRE_OK(floats);
  CHECK(*floats == texels);
  ImageRegion integer = region;
  integer.format = VK_FORMAT_R32_UINT;
  Result<std::vector<float>> refused = test::device().readImageFloats(integer);
  CHECK(refused.status().code() == ErrorCode::invalidArgument);
  CHECK(refused.message().find("ImageRegion.format") != std::string::npos);

  const Status wrong = test::device().writeImage(region, std::as_bytes(std::span(texels)).first(12), kTransferSource);
  CHECK(wrong.code() == ErrorCode::invalidArgument);
  CHECK(wrong.message().find("12 bytes") != std::string::npos);
}
