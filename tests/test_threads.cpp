// Thread safety as glint/context.h documents it: a Context is used from several threads at once, and
// each object is recorded from one thread at a time. Two objects recorded at the same time from two
// threads, into command buffers of their own, must work with validation silent (the layer's thread
// checks included).
//
// The self-test kernel and two WaveSims are recorded this way (recordConcurrently with a lambda that
// records one of them).
#include <glint/headless.h>
#include <glint/reference/wave.h>
#include <glint/wave_sim.h>

#include <array>
#include <algorithm>
#include <atomic>
#include <cstring>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

#include "gpu.h"
#include "wave_test_support.h"
#include "self_test_kernel.h"

using namespace glint;

namespace {

// Command pools and buffers on the test device, one per thread, from raw Vulkan: HeadlessDevice::submit
// uses a single command buffer.
struct ThreadCommands {
  PFN_vkCreateCommandPool createCommandPool = nullptr;
  PFN_vkDestroyCommandPool destroyCommandPool = nullptr;
  PFN_vkAllocateCommandBuffers allocateCommandBuffers = nullptr;
  PFN_vkBeginCommandBuffer beginCommandBuffer = nullptr;
  PFN_vkEndCommandBuffer endCommandBuffer = nullptr;
  PFN_vkQueueSubmit2 queueSubmit2 = nullptr;
  PFN_vkQueueWaitIdle queueWaitIdle = nullptr;

  explicit ThreadCommands(HeadlessDevice& device) {
    auto load = [&](auto& function, const char* name) {
      function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(
          device.getDeviceProcAddr()(device.device(), name));
      REQUIRE(function != nullptr);
    };
    load(createCommandPool, "vkCreateCommandPool");
    load(destroyCommandPool, "vkDestroyCommandPool");
    load(allocateCommandBuffers, "vkAllocateCommandBuffers");
    load(beginCommandBuffer, "vkBeginCommandBuffer");
    load(endCommandBuffer, "vkEndCommandBuffer");
    load(queueSubmit2, "vkQueueSubmit2");
    load(queueWaitIdle, "vkQueueWaitIdle");
  }
};

// Records record(i, cmd) for i = 0 .. count - 1, each on its own thread into its own command buffer, all
// threads released at once; then submits them together and waits. Returns false if a Vulkan call failed.
bool recordConcurrently(HeadlessDevice& device, uint32_t count, const std::function<void(uint32_t, VkCommandBuffer)>& record) {
  ThreadCommands vk(device);
  std::vector<VkCommandPool> pools(count, VK_NULL_HANDLE);
  std::vector<VkCommandBuffer> buffers(count, VK_NULL_HANDLE);
  bool ok = true;
  for (uint32_t i = 0; i < count && ok; ++i) {
    VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    poolInfo.queueFamilyIndex = device.queueFamilyIndex();
    ok = vk.createCommandPool(device.device(), &poolInfo, nullptr, &pools[i]) == VK_SUCCESS;
    VkCommandBufferAllocateInfo allocate{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    allocate.commandPool = pools[i];
    allocate.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    allocate.commandBufferCount = 1;
    ok = ok && vk.allocateCommandBuffers(device.device(), &allocate, &buffers[i]) == VK_SUCCESS;
  }
  std::atomic<uint32_t> waiting{count};
  std::atomic<bool> recorded{ok};
  std::vector<std::thread> threads;
  for (uint32_t i = 0; i < count && ok; ++i) {
    threads.emplace_back([&, i] {
      VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
      begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
      // Every thread starts recording at the same moment, so the recordings overlap.
      waiting.fetch_sub(1);
      while (waiting.load() > 0) std::this_thread::yield();
      if (vk.beginCommandBuffer(buffers[i], &begin) != VK_SUCCESS) recorded = false;
      record(i, buffers[i]);
      if (vk.endCommandBuffer(buffers[i]) != VK_SUCCESS) recorded = false;
    });
  }
  for (std::thread& thread : threads) thread.join();
  ok = recorded.load();
  if (ok) {
    std::vector<VkCommandBufferSubmitInfo> infos(count, {VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO});
    for (uint32_t i = 0; i < count; ++i) infos[i].commandBuffer = buffers[i];
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = count;
    submit.pCommandBufferInfos = infos.data();
    ok = vk.queueSubmit2(device.queue(), 1, &submit, VK_NULL_HANDLE) == VK_SUCCESS &&
         vk.queueWaitIdle(device.queue()) == VK_SUCCESS;
  }
  for (VkCommandPool pool : pools)
    if (pool != VK_NULL_HANDLE) vk.destroyCommandPool(device.device(), pool, nullptr);
  return ok;
}

}  // namespace

TEST_CASE("two objects recorded from two threads at the same time both work, validation silent", "[threads]") {
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  // Created from two threads too: a Context may be used from several at once.
  std::array<std::optional<Result<test::SelfTestKernel>>, 2> kernels;
  {
    std::thread other([&] { kernels[1].emplace(test::SelfTestKernel::create(test::context().state())); });
    kernels[0].emplace(test::SelfTestKernel::create(test::context().state()));
    other.join();
  }
  for (auto& kernel : kernels) GLINT_REQUIRE_OK(*kernel);

  // Each thread records its kernel many times into one command buffer.
  constexpr int kRecordsPerThread = 200;
  REQUIRE(recordConcurrently(device, 2, [&](uint32_t i, VkCommandBuffer cmd) {
    for (int r = 0; r < kRecordsPerThread; ++r) (*kernels[i])->record(cmd);
  }));

  for (auto& kernel : kernels) {
    const ImageRegion region = (*kernel)->region(kTransferSource);
    Result<std::vector<std::byte>> bytes = device.readImage(region);
    GLINT_REQUIRE_OK(bytes);
    std::vector<float> texels(bytes->size() / sizeof(float));
    std::memcpy(texels.data(), bytes->data(), bytes->size());
    CHECK(test::SelfTestKernel::countMismatches(texels) == 0);
  }
}

TEST_CASE("two WaveSims recorded from two threads at the same time match the reference, validation silent",
          "[threads][wave]") {
  test::GpuTest gpu;
  HeadlessDevice& device = test::device();
  WaveSimDesc desc;
  desc.width = 48;
  desc.height = 40;
  desc.edges = WaveEdges::all(WaveBoundary::absorbing);
  desc.maxBodies = 1;
  // Created from two threads at once as well.
  std::array<std::optional<Result<WaveSim>>, 2> sims;
  {
    std::thread other([&] { sims[1].emplace(WaveSim::create(test::context(), desc)); });
    sims[0].emplace(WaveSim::create(test::context(), desc));
    other.join();
  }
  for (auto& sim : sims) GLINT_REQUIRE_OK(*sim);

  // Different water in each, so that a mix-up between the two shows.
  constexpr uint32_t kSteps = 300;
  std::vector<reference::WaveReference> references;
  for (uint32_t i = 0; i < 2; ++i) {
    WaveSim& sim = (*sims[i]).value();
    const std::vector<float> h = test::randomField(desc.width, desc.height, 40 + i, 0.5f);
    GLINT_REQUIRE_OK(sim.setState(h));
    const WaveDrop drop{10.0f + 20.0f * float(i), 20.0f, 3.0f, 0.2f};
    GLINT_REQUIRE_OK(sim.addDrop(drop));
    const WaveBody boat{24.0f, 12.0f + 14.0f * float(i), 0.3f, 4.0f, 2.0f, 0.1f};
    GLINT_REQUIRE_OK(sim.setBody(0, boat));
    references.emplace_back(test::referenceParameters(sim, desc));
    references[i].setState(h);
    references[i].addDrop(drop);
    references[i].setBody(0, boat);
    references[i].applyDisturbances();
    references[i].step(kSteps);
  }
  // Each thread records its WaveSim's frame, all steps in one command buffer.
  REQUIRE(recordConcurrently(device, 2, [&](uint32_t i, VkCommandBuffer cmd) {
    (*sims[i]).value().recordSteps(cmd, kSteps);
  }));
  for (uint32_t i = 0; i < 2; ++i) {
    const WaveSim& sim = (*sims[i]).value();
    const test::HeightField field = test::readState(sim);
    const double difference = test::maxAbsDifference(field.current, references[i].heights());
    const double scale = std::max(0.5, test::maxAbs(references[i].heights()));
    INFO("WaveSim " << i << ": max |GPU - reference| = " << difference);
    CHECK(difference <= 1e-5 * scale);
    CHECK(sim.nonFiniteCellsWhenIdle() == 0);
    CHECK(test::maxAbs(field.current) > 1e-3);
  }
  // And the two really differ.
  CHECK(test::maxAbsDifference(test::readState((*sims[0]).value()).current, test::readState((*sims[1]).value()).current) > 1e-3);
}
