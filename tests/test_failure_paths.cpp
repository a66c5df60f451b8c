// Failure paths: when an allocation fails (the allocation callbacks return null, a Vulkan call runs out
// of memory, a request is larger than the heap), creation returns an error with its message and leaves
// nothing half-built: test::sweepFailures fails every allocation point in turn and checks the ledger.
//
// A new object type plugs in with one TEST_CASE (or one more line in an existing one):
//   test::GpuTest gpu;
//   for (test::Failure kind : kAllFailures)
//     test::sweepFailures(kind, [&] { return WaveSim::create(test::context(), desc).status(); });
#include <glint/context.h>
#include <glint/headless.h>

#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gpu.h"
#include "reliability_objects.h"
#include "pipelines.h"
#include "resources.h"
#include "self_test_kernel.h"
#include "shader_interface.h"

#include <glint_shaders/self_test_comp.spv.h>

using namespace glint;

namespace {

constexpr test::Failure kAllFailures[] = {test::Failure::hostAllocation, test::Failure::vulkanCall};

const char* name(test::Failure kind) {
  return kind == test::Failure::hostAllocation ? "host allocations through the callbacks fail"
                                               : "Vulkan calls fail";
}

}  // namespace

namespace {

// Entry points that return null for one function name: a loader or driver without it.
const char* gMissingFunction = "";
PFN_vkGetInstanceProcAddr gRealInstanceProcAddr = nullptr;
PFN_vkGetDeviceProcAddr gRealDeviceProcAddr = nullptr;

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL instanceProcAddrWithout(VkInstance instance, const char* function) {
  return std::strcmp(function, gMissingFunction) == 0 ? nullptr : gRealInstanceProcAddr(instance, function);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL deviceProcAddrWithout(VkDevice device, const char* function) {
  return std::strcmp(function, gMissingFunction) == 0 ? nullptr : gRealDeviceProcAddr(device, function);
}

}  // namespace

// Context::create allocates nothing (no Vulkan object, nothing through the callbacks), so the sweeps
// find no failure point; what can fail is loading its functions, each named in the error.
TEST_CASE("Context::create allocates nothing that can fail, and names a function it cannot load", "[failures]") {
  test::GpuTest gpu;
  ContextDesc desc = test::device().contextDesc();
  for (test::Failure kind : kAllFailures) {
    INFO(name(kind));
    CHECK(test::sweepFailures(kind, [&] { return Context::create(desc).status(); }) == 0);
  }
  gRealInstanceProcAddr = desc.getInstanceProcAddr;
  gRealDeviceProcAddr = desc.getDeviceProcAddr != nullptr
                            ? desc.getDeviceProcAddr
                            : test::device().getDeviceProcAddr();
  desc.getInstanceProcAddr = &instanceProcAddrWithout;
  desc.getDeviceProcAddr = &deviceProcAddrWithout;
  const std::pair<const char*, const char*> cases[] = {
      {"vkGetPhysicalDeviceProperties2", "ContextDesc.getInstanceProcAddr returned null for vkGetPhysicalDeviceProperties2"},
      {"vkCmdDispatch", "could not load the device function vkCmdDispatch"},
      {"vkCmdPipelineBarrier2", "could not load the device function vkCmdPipelineBarrier2"}};
  for (const auto& [function, message] : cases) {
    gMissingFunction = function;
    Result<Context> context = Context::create(desc);
    REQUIRE_FALSE(context.ok());
    INFO(context.message());
    CHECK(context.status().code() == ErrorCode::missingFeature);
    CHECK(context.message().find(message) != std::string::npos);
  }
  gMissingFunction = "";
  GLINT_REQUIRE_OK(Context::create(desc));  // the wrappers themselves load everything
}

TEST_CASE("the self-test kernel (pipeline, image, descriptors) fails cleanly at every allocation", "[failures]") {
  test::GpuTest gpu;
  const detail::ContextState& context = test::context().state();
  for (test::Failure kind : kAllFailures) {
    INFO(name(kind));
    const uint32_t points = test::sweepFailures(kind, [&] { return test::SelfTestKernel::create(context).status(); });
    CHECK(points > 0);  // it allocates, so something must have failed along the way
  }
}

TEST_CASE("images, views, buffers, pipelines and descriptor pools fail cleanly at every allocation", "[failures]") {
  test::GpuTest gpu;
  const detail::ContextState& context = test::context().state();
  std::vector<std::pair<const char*, std::function<Status()>>> attempts;
  attempts.emplace_back("createImage and createMipView", [&]() -> Status {
    detail::ImageDesc desc;
    desc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    desc.width = 16;
    desc.height = 8;
    desc.mipLevels = 2;
    desc.usage = VK_IMAGE_USAGE_STORAGE_BIT;
    desc.name = "failing image";
    Result<detail::GpuImage> image = detail::createImage(context, desc);
    if (!image) return image.status();
    Result<VkImageView> view = detail::createMipView(context, image.value(), 1);
    if (view) context.vk.vkDestroyImageView(context.device, view.value(), context.allocator);
    detail::destroy(context, image.value());
    return view.status();
  });
  for (detail::MemoryUse use : {detail::MemoryUse::deviceLocal, detail::MemoryUse::hostVisible}) {
    attempts.emplace_back(use == detail::MemoryUse::deviceLocal ? "createBuffer (device-local)"
                                                                : "createBuffer (host-visible, mapped)",
                          [&context, use]() -> Status {
                            Result<detail::GpuBuffer> buffer = detail::createBuffer(
                                context, 256, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, use, "failing buffer");
                            if (buffer) detail::destroy(context, buffer.value());
                            return buffer.status();
                          });
  }
  const VkDescriptorSetLayoutBinding bindings[] = {detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)};
  attempts.emplace_back("createComputePipeline, createDescriptorPool, allocateDescriptorSet", [&]() -> Status {
    detail::ComputePipelineDesc desc;
    desc.name = "failing pipeline";
    desc.spirv = spirv::self_test_comp;
    desc.bindings = bindings;
    desc.pushConstantSize = sizeof(glint::gpu::SelfTestConstants);
    Result<detail::ComputePipeline> pipeline = detail::createComputePipeline(context, desc);
    if (!pipeline) return pipeline.status();
    Result<VkDescriptorPool> pool = detail::createDescriptorPool(context, bindings, 1, "failing pool");
    Status status = pool.status();
    if (pool) {
      status = detail::allocateDescriptorSet(context, pool.value(), pipeline->setLayout, "failing set").status();
      context.vk.vkDestroyDescriptorPool(context.device, pool.value(), context.allocator);
    }
    detail::destroy(context, pipeline.value());
    return status;
  });
  for (const auto& [what, attempt] : attempts) {
    for (test::Failure kind : kAllFailures) {
      INFO(what << ": " << name(kind));
      CHECK(test::sweepFailures(kind, attempt) > 0);
    }
  }
}

TEST_CASE("HeadlessDevice::readImage and writeImage fail cleanly when their staging buffer cannot be made",
          "[failures]") {
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  Result<test::SelfTestKernel> kernel = test::SelfTestKernel::create(test::context().state());
  GLINT_REQUIRE_OK(kernel);
  ImageRegion region = kernel->region();
  std::vector<float> texels(size_t(region.width) * region.height);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = float(i);
  GLINT_REQUIRE_OK(device.writeImage(region, std::as_bytes(std::span(texels)), kTransferSource));
  region.state = kTransferSource;
  for (test::Failure kind : kAllFailures) {
    INFO(name(kind));
    CHECK(test::sweepFailures(kind, [&] {
            return device.writeImage(region, std::as_bytes(std::span(texels)), kTransferSource);
          }) > 0);
    CHECK(test::sweepFailures(kind, [&] { return device.readImage(region).status(); }) > 0);
  }
  // After all those failures the image still holds what was written.
  Result<std::vector<std::byte>> bytes = device.readImage(region);
  GLINT_REQUIRE_OK(bytes);
  REQUIRE(bytes->size() == texels.size() * sizeof(float));
  CHECK(std::memcmp(bytes->data(), texels.data(), bytes->size()) == 0);
}

TEST_CASE("a device memory request larger than its heap is refused before Vulkan sees it", "[failures]") {
  test::GpuTest gpu;
  const detail::ContextState& context = test::context().state();
  const test::LedgerSnapshot before = test::ledger().snapshot();
  VkDeviceSize largestHeap = 0;
  for (uint32_t i = 0; i < context.memoryProperties.memoryHeapCount; ++i)
    largestHeap = std::max(largestHeap, context.memoryProperties.memoryHeaps[i].size);
  INFO("largest heap: " << largestHeap << " bytes");

  SECTION("a buffer") {
    Result<detail::GpuBuffer> buffer = detail::createBuffer(context, largestHeap + 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                            detail::MemoryUse::deviceLocal, "huge buffer");
    if (buffer) detail::destroy(context, buffer.value());
    REQUIRE_FALSE(buffer.ok());
    INFO(buffer.message());
    CHECK(buffer.status().code() == ErrorCode::outOfMemory);
    CHECK(buffer.message().find("huge buffer") != std::string::npos);
    CHECK(buffer.message().find(std::to_string(largestHeap)) != std::string::npos);
  }
  SECTION("an image") {
    detail::ImageDesc desc;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.width = 8192;
    desc.height = 8192;
    desc.arrayLayers = uint32_t(largestHeap / (VkDeviceSize(8192) * 8192 * 16)) + 1;
    desc.usage = VK_IMAGE_USAGE_STORAGE_BIT;
    desc.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
    desc.name = "huge image";
    Result<detail::GpuImage> image = detail::createImage(context, desc);
    if (image) detail::destroy(context, image.value());
    REQUIRE_FALSE(image.ok());
    INFO(image.message());
    CHECK(image.status().code() == ErrorCode::outOfMemory);
    CHECK(image.message().find("huge image") != std::string::npos);
  }
  CHECK(test::ledger().snapshot() == before);
}

TEST_CASE("an image or buffer Vulkan would reject is refused with the reason, before anything is created",
          "[failures]") {
  test::GpuTest gpu;
  const detail::ContextState& context = test::context().state();
  const test::LedgerSnapshot before = test::ledger().snapshot();
  auto refused = [&](detail::ImageDesc desc, ErrorCode code, const char* fragment) {
    desc.name = "checked image";
    Result<detail::GpuImage> image = detail::createImage(context, desc);
    if (image) detail::destroy(context, image.value());
    REQUIRE_FALSE(image.ok());
    INFO(image.message());
    CHECK(image.status().code() == code);
    CHECK(image.message().find("checked image") != std::string::npos);
    CHECK(image.message().find(fragment) != std::string::npos);
  };
  detail::ImageDesc good;
  good.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  good.width = 64;
  good.height = 32;
  good.usage = VK_IMAGE_USAGE_STORAGE_BIT;

  detail::ImageDesc desc = good;
  desc.height = 0;
  refused(desc, ErrorCode::invalidArgument, "64 x 0");
  desc = good;
  desc.width = context.properties.limits.maxImageDimension2D + 1;
  refused(desc, ErrorCode::invalidArgument, std::to_string(desc.width).c_str());
  desc = good;
  desc.mipLevels = 8;  // a 64 x 32 image has 7
  refused(desc, ErrorCode::invalidArgument, "8 mip levels");
  desc = good;
  desc.format = VK_FORMAT_R8G8B8A8_SRGB;  // sRGB formats have no storage usage
  refused(desc, ErrorCode::unsupportedFormat, "usage");

  Result<detail::GpuBuffer> empty =
      detail::createBuffer(context, 0, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, detail::MemoryUse::deviceLocal, "empty buffer");
  CHECK(empty.status().code() == ErrorCode::invalidArgument);
  CHECK(empty.message().find("empty buffer") != std::string::npos);
  CHECK(test::ledger().snapshot() == before);
}

namespace {

// What a failure's message says failed: the text before " failed", without the Vulkan call around it
// ("vkCreateImage(WaveSim height) failed: ..." -> "WaveSim height", "vkCreateDescriptorPool for specular
// LUT bake failed: ..." -> "specular LUT bake", "WaveSim step failed: ..." -> "WaveSim step").
std::string whatFailed(const std::string& message) {
  std::string what = message.substr(0, message.find(" failed"));
  if (what.rfind("vk", 0) == 0) {
    const size_t open = what.find('('), forWord = what.find(" for ");
    if (open != std::string::npos && what.back() == ')') what = what.substr(open + 1, what.size() - open - 2);
    else if (forWord != std::string::npos) what = what.substr(forWord + 5);
    else what.clear();  // a bare call: which object's?
  }
  return what;
}

// Sweeps `attempt` with every kind of failure and checks, besides what sweepFailures checks, that every
// failure's message says what failed: the resource or pipeline by its name, not only the Vulkan call or
// a mip level.
void sweepObject(const char* object, const std::function<Status()>& attempt) {
  for (test::Failure kind : kAllFailures) {
    INFO(object << ": " << name(kind));
    std::vector<std::string> messages;
    const uint32_t points = test::sweepFailures(kind, [&] {
      Status status = attempt();
      if (!status.ok()) messages.push_back(status.message());
      return status;
    });
    CHECK(points > 0);
    std::printf("%s: %s at each of %u failure points, cleanly\n", object, name(kind), points);
    for (const std::string& message : messages) {
      INFO(message);
      const std::string what = whatFailed(message);
      CHECK(what.size() >= 3);
      CHECK(what.rfind("mip ", 0) != 0);
    }
  }
}

}  // namespace

TEST_CASE("WaveSim::create and its upload ring fail cleanly at every allocation, naming what failed", "[failures][wave]") {
  test::GpuTest gpu;
  sweepObject("WaveSim", [] { return test::createAndDestroyWaveSim(test::context()); });
}

TEST_CASE("ToksvigMipGenerator::create fails cleanly at every allocation, naming what failed", "[failures][toksvig]") {
  test::GpuTest gpu;
  for (MipPath path : {MipPath::singlePass, MipPath::perLevel})
    sweepObject("ToksvigMipGenerator", [path] {
      return ToksvigMipGenerator::create(test::context(), test::smallToksvigDesc(path)).status();
    });
}

TEST_CASE("SpecularLutBaker::create fails cleanly at every allocation, naming what failed", "[failures][lut]") {
  test::GpuTest gpu;
  sweepObject("SpecularLutBaker", [] { return SpecularLutBaker::create(test::context(), test::smallLutDesc()).status(); });
}
