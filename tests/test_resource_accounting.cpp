// Resource accounting: everything glint creates is destroyed, with the allocator it was given, and
// creating and destroying each object type a thousand times leaves host and device memory flat.
//
// A new object type plugs in with one more entry in objectCycles() below:
//   list.push_back({"WaveSim", kCycles, [](HeadlessDevice& device) {
//     return WaveSim::create(device.context(), smallDesc()).status();   // the temporary dies here
//   }});
// and both cycle tests (a hundred cycles with validation, a thousand for process memory) run it. Its
// Vulkan objects are counted by the ledger as long as their types are in GLINT_LEDGER_OBJECTS
// (resource_ledger.h).
#include <glint/context.h>
#include <glint/headless.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <optional>
#include <vector>

#include "gpu.h"
#include "reliability_objects.h"
#include "sanitizer_build.h"
#include "resources.h"
#include "self_test_kernel.h"
#include "vulkan_functions.h"

using namespace glint;

namespace {

// A thousand in the default build. The sanitizer build (Debug, every allocation tracked) runs a tenth
// of each count, at least 10: there LeakSanitizer checks every allocation at exit as well, and a
// thousand WaveSim cycles alone took longer than the test timeout of 600 s.
constexpr uint32_t kScale = test::kSanitizerBuild ? 10 : 1;
constexpr uint32_t scaled(uint32_t cycles) { return cycles / kScale > 10 ? cycles / kScale : 10; }
constexpr uint32_t kCycles = scaled(1000);
// The run with validation checks that nothing is left for the layer or the ledger to report, which a
// leak of one object or one byte a cycle fails at any count; the layer multiplies the cost of every
// create, so it runs a hundred cycles of each type (the thousand WaveSim cycles alone took minutes).
// The thousand run on the device without it, where the process memory is measured. The Toksvig
// single-pass pipeline alone takes about 0.3 s to create on lavapipe (README: Performance), so that
// one variant runs kSlowCycles both ways; the per-level variant shares every other resource.
constexpr uint32_t kValidatedCycles = scaled(100);
constexpr uint32_t kSlowCycles = scaled(20);
// Over the 900 measured cycles (225 for the transfers): a leak of 300 bytes per cycle (1.2 KiB for the
// transfers) exceeds the heap bound; lavapipe itself keeps about 25 bytes per shader module. Resident memory is looser: memory freed by the driver's threads
// stays resident in their allocator arenas, and a pipeline's compiled code is freed only at a later
// submission, so it varies by a few MiB from one run to the next.
constexpr test::MemoryBounds kProcessBounds{256 << 10, 16 << 20};

}  // namespace

TEST_CASE("every create and destroy glint loads is counted by the ledger", "[resources]") {
  // A function added to glint's table that makes or frees something must be wrapped by the ledger
  // (GLINT_LEDGER_OBJECTS), or the accounting tests would not see what it makes.
  const char* const names[] = {
#define GLINT_NAME(name) #name,
      GLINT_DEVICE_FUNCTIONS(GLINT_NAME)
#undef GLINT_NAME
  };
  for (const char* name : names) {
    const bool makesOrFrees = std::strncmp(name, "vkCreate", 8) == 0 || std::strncmp(name, "vkDestroy", 9) == 0 ||
                              std::strncmp(name, "vkAllocate", 10) == 0 || std::strncmp(name, "vkFree", 6) == 0;
    INFO(name);
    if (makesOrFrees) CHECK(test::ResourceLedger::wraps(name));
  }
}

TEST_CASE("the ledger sees an object that is not destroyed, and its memory", "[resources]") {
  test::GpuTest gpu;
  const detail::ContextState& context = test::context().state();
  const test::LedgerSnapshot before = test::ledger().snapshot();
  detail::ImageDesc desc;
  desc.format = VK_FORMAT_R32_SFLOAT;
  desc.width = 64;
  desc.height = 64;
  desc.usage = VK_IMAGE_USAGE_STORAGE_BIT;
  Result<detail::GpuImage> image = detail::createImage(context, desc);
  GLINT_REQUIRE_OK(image);
  const test::LedgerSnapshot during = test::ledger().snapshot();
  CHECK(during.liveObjects[size_t(test::ObjectType::Image)] == before.liveObjects[size_t(test::ObjectType::Image)] + 1);
  CHECK(during.liveObjects[size_t(test::ObjectType::ImageView)] ==
        before.liveObjects[size_t(test::ObjectType::ImageView)] + 1);
  CHECK(during.deviceMemoryBytes >= before.deviceMemoryBytes + 64 * 64 * 4);
  CHECK(during.hostAllocations > before.hostAllocations);  // lavapipe allocates through the callbacks
  CHECK(during.differenceFrom(before).find("VkImage +1") != std::string::npos);
  detail::destroy(context, image.value());
  CHECK(test::ledger().snapshot() == before);
}

namespace {

// One create-and-destroy cycle of each object type glint has, on a device, and how many cycles to run.
struct ObjectCycle {
  const char* name;
  uint32_t cycles;
  std::function<Status(HeadlessDevice&)> run;
};

std::vector<ObjectCycle> objectCycles() {
  std::vector<ObjectCycle> list;
  list.push_back({"Context", kCycles, [](HeadlessDevice& device) {
                    return Context::create(device.contextDesc()).status();
                  }});
  list.push_back({"compute pipeline, storage image, descriptor pool and set (the self-test kernel)", kCycles,
                  [](HeadlessDevice& device) { return test::SelfTestKernel::create(device.context().state()).status(); }});
  list.push_back({"image with a view of each mip level", kCycles, [](HeadlessDevice& device) -> Status {
                    const detail::ContextState& context = device.context().state();
                    detail::ImageDesc desc;
                    desc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
                    desc.width = 32;
                    desc.height = 16;
                    desc.mipLevels = detail::mipCount(32, 16);
                    desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
                    Result<detail::GpuImage> image = detail::createImage(context, desc);
                    if (!image) return image.status();
                    Status status;
                    for (uint32_t mip = 0; mip < desc.mipLevels && status.ok(); ++mip) {
                      Result<VkImageView> view = detail::createMipView(context, image.value(), mip);
                      if (view) context.vk.vkDestroyImageView(context.device, view.value(), context.allocator);
                      status = view.status();
                    }
                    detail::destroy(context, image.value());
                    return status;
                  }});
  list.push_back({"device-local and host-visible buffers", kCycles, [](HeadlessDevice& device) -> Status {
                    const detail::ContextState& context = device.context().state();
                    for (detail::MemoryUse use : {detail::MemoryUse::deviceLocal, detail::MemoryUse::hostVisible}) {
                      Result<detail::GpuBuffer> buffer = detail::createBuffer(
                          context, 4096, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, use, "accounting buffer");
                      if (!buffer) return buffer.status();
                      detail::destroy(context, buffer.value());
                    }
                    return {};
                  }});
  // A submit and a wait each, so a few hundred: enough to show a leak per call.
  list.push_back({"HeadlessDevice::writeImage and readImage (their staging buffers)", kCycles / 4,
                  [](HeadlessDevice& device) -> Status {
                    Result<test::SelfTestKernel> kernel = test::SelfTestKernel::create(device.context().state());
                    if (!kernel) return kernel.status();
                    ImageRegion region = kernel->region();
                    const std::vector<float> texels(size_t(region.width) * region.height, 0.5f);
                    if (Status status = device.writeImage(region, std::as_bytes(std::span(texels)), kTransferSource); !status)
                      return status;
                    region.state = kTransferSource;
                    return device.readImage(region).status();
                  }});
  list.push_back({"WaveSim (blend image, bodies, obstacle upload ring)", kCycles,
                  [](HeadlessDevice& device) { return test::createAndDestroyWaveSim(device.context()); }});
  for (MipPath path : {MipPath::singlePass, MipPath::perLevel})
    list.push_back({path == MipPath::singlePass ? "ToksvigMipGenerator (single pass, every chain)"
                                                : "ToksvigMipGenerator (per level, every chain)",
                    path == MipPath::singlePass ? kSlowCycles : kCycles, [path](HeadlessDevice& device) {
                      return ToksvigMipGenerator::create(device.context(), test::smallToksvigDesc(path)).status();
                    }});
  list.push_back({"SpecularLutBaker", kCycles, [](HeadlessDevice& device) {
                    return SpecularLutBaker::create(device.context(), test::smallLutDesc()).status();
                  }});
  return list;
}

}  // namespace

TEST_CASE("each object type created and destroyed a hundred times with validation leaves nothing behind",
          "[resources]") {
  // On the test device: validation on, so every cycle is also checked by the layer.
  test::GpuTest gpu;
  for (const ObjectCycle& cycle : objectCycles()) {
    INFO(cycle.name);
    const auto start = std::chrono::steady_clock::now();
    const uint32_t cycles = std::min(cycle.cycles, kValidatedCycles);
    test::expectFlatResources(test::device(), cycles, std::nullopt, [&] { return cycle.run(test::device()); });
    std::printf("%s: %u cycles with validation in %.1f s\n", cycle.name, cycles,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

TEST_CASE("each object type created and destroyed a thousand times leaves process memory flat", "[resources]") {
  // On a device without the validation layer, which keeps memory of its own for each pipeline it saw
  // (lsan.supp); the ledger counts this device's objects too.
  HeadlessDesc desc;
  desc.adjustContextDesc = [](ContextDesc& contextDesc) { test::ledger().install(contextDesc); };
  Result<HeadlessDevice> device = HeadlessDevice::create(desc);
  GLINT_REQUIRE_OK(device);
  for (const ObjectCycle& cycle : objectCycles()) {
    INFO(cycle.name);
    const auto start = std::chrono::steady_clock::now();
    test::expectFlatResources(device.value(), cycle.cycles, kProcessBounds, [&] { return cycle.run(device.value()); });
    std::printf("%s: %u cycles in %.1f s\n", cycle.name, cycle.cycles,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
}

TEST_CASE("a thousand submissions leave the headless device's memory flat", "[resources]") {
  // Regression: HeadlessDevice::submit allocated a command buffer per call and only reset the pool,
  // which keeps them all, so every submit kept about 5 KiB until the device was destroyed. A device
  // without the validation layer, which itself keeps a few KiB per submission.
  Result<HeadlessDevice> device = HeadlessDevice::create();
  GLINT_REQUIRE_OK(device);
  auto submitEmpty = [&] { return device->submit([](VkCommandBuffer) {}); };
  for (int i = 0; i < 200; ++i) GLINT_REQUIRE_OK(submitEmpty());
  const test::ProcessMemory before = test::processMemory();
  for (int i = 0; i < 2000; ++i) GLINT_REQUIRE_OK(submitEmpty());
  const int64_t growth = test::processMemory().heap - before.heap;
  INFO("heap grew by " << growth << " bytes over 2000 submissions");
  CHECK(growth <= (1 << 20));  // 2000 leaked command buffers were about 10 MiB
}
