#include "resource_ledger.h"

#include <catch2/catch.hpp>

#include "gpu.h"

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <unordered_map>
#include <utility>

#include "sanitizer_build.h"
#ifdef GLINT_TEST_ASAN
#include <sanitizer/allocator_interface.h>
#endif

namespace glint::test {

const char* toString(ObjectType type) {
  switch (type) {
#define GLINT_LEDGER_NAME(name) \
  case ObjectType::name: return "Vk" #name;
    GLINT_LEDGER_OBJECTS(GLINT_LEDGER_NAME)
#undef GLINT_LEDGER_NAME
    case ObjectType::Pipeline: return "VkPipeline";
    case ObjectType::DeviceMemory: return "VkDeviceMemory";
    case ObjectType::count: break;
  }
  return "?";
}

std::string LedgerSnapshot::differenceFrom(const LedgerSnapshot& before) const {
  std::string text;
  auto add = [&](const std::string& what, int64_t now, int64_t then) {
    if (now == then) return;
    const int64_t change = now - then;
    text += (text.empty() ? "" : ", ") + what + " " + (change > 0 ? "+" : "") + std::to_string(change);
  };
  for (size_t i = 0; i < liveObjects.size(); ++i)
    add(toString(ObjectType(i)), liveObjects[i], before.liveObjects[i]);
  add("device memory bytes", deviceMemoryBytes, before.deviceMemoryBytes);
  add("host allocations through the callbacks", hostAllocations, before.hostAllocations);
  add("host bytes through the callbacks", hostBytes, before.hostBytes);
  add("create/destroy calls without ContextDesc.allocator", foreignAllocatorCalls, before.foreignAllocatorCalls);
  add("destroys of unknown handles", unknownHandles, before.unknownHandles);
  return text;
}

namespace {

// The handle an injected failure leaves in a create's output. Vulkan leaves a failed create's output
// undefined, so glint must not destroy it; a destroy of this value is counted as an unknown handle and
// never reaches the driver.
constexpr uint64_t kFailedHandle = 0xfa11edfa11ed0000ull;

// The real functions the wrappers call: the loader's, which dispatch on any device of the instance.
struct RealFunctions {
  PFN_vkGetInstanceProcAddr getInstanceProcAddr = nullptr;
  PFN_vkGetDeviceProcAddr getDeviceProcAddr = nullptr;
#define GLINT_LEDGER_REAL(name) \
  PFN_vkCreate##name create##name = nullptr; \
  PFN_vkDestroy##name destroy##name = nullptr;
  GLINT_LEDGER_OBJECTS(GLINT_LEDGER_REAL)
#undef GLINT_LEDGER_REAL
  PFN_vkCreateComputePipelines createComputePipelines = nullptr;
  PFN_vkCreateGraphicsPipelines createGraphicsPipelines = nullptr;
  PFN_vkDestroyPipeline destroyPipeline = nullptr;
  PFN_vkAllocateMemory allocateMemory = nullptr;
  PFN_vkFreeMemory freeMemory = nullptr;
  PFN_vkAllocateDescriptorSets allocateDescriptorSets = nullptr;
  PFN_vkBindImageMemory bindImageMemory = nullptr;
  PFN_vkBindBufferMemory bindBufferMemory = nullptr;
  PFN_vkMapMemory mapMemory = nullptr;
};

struct LedgerState {
  mutable std::mutex mutex;
  RealFunctions real;
  VkAllocationCallbacks callbacks{};
  LedgerSnapshot counts;
  std::map<std::pair<ObjectType, uint64_t>, VkDeviceSize> live;  // handle -> bytes (device memory)
  std::unordered_map<void*, size_t> hostBlocks;
  Failure failing = Failure::none;
  uint64_t successesLeft = 0;
  uint64_t injected = 0;

  // One fallible event of `kind`: true when it must fail.
  bool fails(Failure kind) {
    std::lock_guard lock(mutex);
    if (failing != kind) return false;
    if (successesLeft > 0) {
      --successesLeft;
      return false;
    }
    ++injected;
    return true;
  }

  void checkAllocator(const VkAllocationCallbacks* allocator) {
    if (allocator == &callbacks) return;
    std::lock_guard lock(mutex);
    ++counts.foreignAllocatorCalls;
  }

  void created(ObjectType type, uint64_t handle, VkDeviceSize bytes = 0) {
    std::lock_guard lock(mutex);
    live[{type, handle}] = bytes;
    ++counts.liveObjects[size_t(type)];
    counts.deviceMemoryBytes += int64_t(bytes);
  }

  // False when the real destroy must not see the handle: the value a failed create left (below).
  bool destroyed(ObjectType type, uint64_t handle) {
    if (handle == 0) return true;  // destroying VK_NULL_HANDLE is valid and does nothing
    std::lock_guard lock(mutex);
    auto found = live.find({type, handle});
    if (found == live.end()) {
      ++counts.unknownHandles;
      return handle != kFailedHandle;
    }
    --counts.liveObjects[size_t(type)];
    counts.deviceMemoryBytes -= int64_t(found->second);
    live.erase(found);
    return true;
  }
};

LedgerState& state() {
  static LedgerState instance;
  return instance;
}

// What a failed create leaves in its output: Vulkan leaves it undefined, so glint must not destroy it.
template <class Handle>
Handle failedHandle() {
  return reinterpret_cast<Handle>(kFailedHandle);
}

template <class Handle>
uint64_t handleValue(Handle handle) {
  return reinterpret_cast<uint64_t>(handle);
}

// Host memory: aligned blocks from the C library, remembered with their size.
VKAPI_ATTR void* VKAPI_CALL allocateHost(void*, size_t size, size_t alignment, VkSystemAllocationScope) {
  LedgerState& s = state();
  if (s.fails(Failure::hostAllocation)) return nullptr;
  void* block = nullptr;
  if (posix_memalign(&block, std::max(alignment, alignof(std::max_align_t)), std::max<size_t>(size, 1)) != 0)
    return nullptr;
  std::lock_guard lock(s.mutex);
  s.hostBlocks[block] = size;
  ++s.counts.hostAllocations;
  s.counts.hostBytes += int64_t(size);
  return block;
}

VKAPI_ATTR void VKAPI_CALL freeHost(void*, void* block) {
  if (block == nullptr) return;
  LedgerState& s = state();
  {
    std::lock_guard lock(s.mutex);
    auto found = s.hostBlocks.find(block);
    if (found == s.hostBlocks.end()) {
      ++s.counts.unknownHandles;
      return;  // not ours: leave it alone rather than corrupt the heap
    }
    --s.counts.hostAllocations;
    s.counts.hostBytes -= int64_t(found->second);
    s.hostBlocks.erase(found);
  }
  std::free(block);
}

VKAPI_ATTR void* VKAPI_CALL reallocateHost(void* user, void* original, size_t size, size_t alignment,
                                           VkSystemAllocationScope scope) {
  if (original == nullptr) return allocateHost(user, size, alignment, scope);
  if (size == 0) {
    freeHost(user, original);
    return nullptr;
  }
  size_t oldSize = 0;
  {
    LedgerState& s = state();
    std::lock_guard lock(s.mutex);
    auto found = s.hostBlocks.find(original);
    if (found == s.hostBlocks.end()) return nullptr;
    oldSize = found->second;
  }
  void* block = allocateHost(user, size, alignment, scope);
  if (block == nullptr) return nullptr;  // the original stays valid, as Vulkan requires
  std::memcpy(block, original, std::min(oldSize, size));
  freeHost(user, original);
  return block;
}

#define GLINT_LEDGER_WRAP(name)                                                                          \
  VKAPI_ATTR VkResult VKAPI_CALL create##name(VkDevice device, const Vk##name##CreateInfo* info,         \
                                              const VkAllocationCallbacks* allocator, Vk##name* out) {   \
    LedgerState& s = state();                                                                            \
    s.checkAllocator(allocator);                                                                         \
    if (s.fails(Failure::vulkanCall)) {                                                                  \
      *out = failedHandle<Vk##name>();                                                                   \
      return VK_ERROR_OUT_OF_HOST_MEMORY;                                                                \
    }                                                                                                    \
    const VkResult result = s.real.create##name(device, info, allocator, out);                          \
    if (result == VK_SUCCESS) s.created(ObjectType::name, handleValue(*out));                            \
    return result;                                                                                       \
  }                                                                                                      \
  VKAPI_ATTR void VKAPI_CALL destroy##name(VkDevice device, Vk##name handle,                             \
                                           const VkAllocationCallbacks* allocator) {                    \
    LedgerState& s = state();                                                                            \
    s.checkAllocator(allocator);                                                                         \
    if (s.destroyed(ObjectType::name, handleValue(handle))) s.real.destroy##name(device, handle, allocator); \
  }
GLINT_LEDGER_OBJECTS(GLINT_LEDGER_WRAP)
#undef GLINT_LEDGER_WRAP

template <class Info, class Create>
VkResult createPipelines(Create create, VkDevice device, VkPipelineCache cache, uint32_t count, const Info* infos,
                         const VkAllocationCallbacks* allocator, VkPipeline* out) {
  LedgerState& s = state();
  s.checkAllocator(allocator);
  if (s.fails(Failure::vulkanCall)) {
    std::fill(out, out + count, failedHandle<VkPipeline>());
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  const VkResult result = create(device, cache, count, infos, allocator, out);
  // A failed call may still have created some of the pipelines; those are the caller's to destroy.
  for (uint32_t i = 0; i < count; ++i)
    if (out[i] != VK_NULL_HANDLE) s.created(ObjectType::Pipeline, handleValue(out[i]));
  return result;
}

VKAPI_ATTR VkResult VKAPI_CALL createComputePipelines(VkDevice device, VkPipelineCache cache, uint32_t count,
                                                      const VkComputePipelineCreateInfo* infos,
                                                      const VkAllocationCallbacks* allocator, VkPipeline* out) {
  return createPipelines(state().real.createComputePipelines, device, cache, count, infos, allocator, out);
}

VKAPI_ATTR VkResult VKAPI_CALL createGraphicsPipelines(VkDevice device, VkPipelineCache cache, uint32_t count,
                                                       const VkGraphicsPipelineCreateInfo* infos,
                                                       const VkAllocationCallbacks* allocator, VkPipeline* out) {
  return createPipelines(state().real.createGraphicsPipelines, device, cache, count, infos, allocator, out);
}

VKAPI_ATTR void VKAPI_CALL destroyPipeline(VkDevice device, VkPipeline pipeline, const VkAllocationCallbacks* allocator) {
  LedgerState& s = state();
  s.checkAllocator(allocator);
  if (s.destroyed(ObjectType::Pipeline, handleValue(pipeline))) s.real.destroyPipeline(device, pipeline, allocator);
}

VKAPI_ATTR VkResult VKAPI_CALL allocateMemory(VkDevice device, const VkMemoryAllocateInfo* info,
                                              const VkAllocationCallbacks* allocator, VkDeviceMemory* out) {
  LedgerState& s = state();
  s.checkAllocator(allocator);
  if (s.fails(Failure::vulkanCall)) {
    *out = failedHandle<VkDeviceMemory>();
    return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  }
  const VkResult result = s.real.allocateMemory(device, info, allocator, out);
  if (result == VK_SUCCESS) s.created(ObjectType::DeviceMemory, handleValue(*out), info->allocationSize);
  return result;
}

VKAPI_ATTR void VKAPI_CALL freeMemory(VkDevice device, VkDeviceMemory memory, const VkAllocationCallbacks* allocator) {
  LedgerState& s = state();
  s.checkAllocator(allocator);
  if (s.destroyed(ObjectType::DeviceMemory, handleValue(memory))) s.real.freeMemory(device, memory, allocator);
}

// Descriptor sets go with their pool, so they are not counted; their allocation can still fail.
VKAPI_ATTR VkResult VKAPI_CALL allocateDescriptorSets(VkDevice device, const VkDescriptorSetAllocateInfo* info,
                                                      VkDescriptorSet* out) {
  LedgerState& s = state();
  if (s.fails(Failure::vulkanCall)) {
    std::fill(out, out + info->descriptorSetCount, failedHandle<VkDescriptorSet>());
    return VK_ERROR_OUT_OF_POOL_MEMORY;
  }
  return s.real.allocateDescriptorSets(device, info, out);
}

VKAPI_ATTR VkResult VKAPI_CALL bindImageMemory(VkDevice device, VkImage image, VkDeviceMemory memory,
                                               VkDeviceSize offset) {
  LedgerState& s = state();
  if (s.fails(Failure::vulkanCall)) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  return s.real.bindImageMemory(device, image, memory, offset);
}

VKAPI_ATTR VkResult VKAPI_CALL bindBufferMemory(VkDevice device, VkBuffer buffer, VkDeviceMemory memory,
                                                VkDeviceSize offset) {
  LedgerState& s = state();
  if (s.fails(Failure::vulkanCall)) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  return s.real.bindBufferMemory(device, buffer, memory, offset);
}

VKAPI_ATTR VkResult VKAPI_CALL mapMemory(VkDevice device, VkDeviceMemory memory, VkDeviceSize offset,
                                         VkDeviceSize size, VkMemoryMapFlags flags, void** data) {
  LedgerState& s = state();
  if (s.fails(Failure::vulkanCall)) return VK_ERROR_MEMORY_MAP_FAILED;
  return s.real.mapMemory(device, memory, offset, size, flags, data);
}

struct Wrapper {
  const char* name;
  PFN_vkVoidFunction function;
};

const Wrapper kWrappers[] = {
#define GLINT_LEDGER_ENTRY(name)                                                   \
  {"vkCreate" #name, reinterpret_cast<PFN_vkVoidFunction>(&create##name)},       \
      {"vkDestroy" #name, reinterpret_cast<PFN_vkVoidFunction>(&destroy##name)},
    GLINT_LEDGER_OBJECTS(GLINT_LEDGER_ENTRY)
#undef GLINT_LEDGER_ENTRY
    {"vkCreateComputePipelines", reinterpret_cast<PFN_vkVoidFunction>(&createComputePipelines)},
    {"vkCreateGraphicsPipelines", reinterpret_cast<PFN_vkVoidFunction>(&createGraphicsPipelines)},
    {"vkDestroyPipeline", reinterpret_cast<PFN_vkVoidFunction>(&destroyPipeline)},
    {"vkAllocateMemory", reinterpret_cast<PFN_vkVoidFunction>(&allocateMemory)},
    {"vkFreeMemory", reinterpret_cast<PFN_vkVoidFunction>(&freeMemory)},
    {"vkAllocateDescriptorSets", reinterpret_cast<PFN_vkVoidFunction>(&allocateDescriptorSets)},
    {"vkBindImageMemory", reinterpret_cast<PFN_vkVoidFunction>(&bindImageMemory)},
    {"vkBindBufferMemory", reinterpret_cast<PFN_vkVoidFunction>(&bindBufferMemory)},
    {"vkMapMemory", reinterpret_cast<PFN_vkVoidFunction>(&mapMemory)},
};

PFN_vkVoidFunction wrapperFor(const char* name) {
  for (const Wrapper& wrapper : kWrappers)
    if (std::strcmp(wrapper.name, name) == 0) return wrapper.function;
  return nullptr;
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL ledgerGetDeviceProcAddr(VkDevice device, const char* name) {
  if (PFN_vkVoidFunction wrapper = wrapperFor(name)) return wrapper;
  return state().real.getDeviceProcAddr(device, name);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL ledgerGetInstanceProcAddr(VkInstance instance, const char* name) {
  if (std::strcmp(name, "vkGetDeviceProcAddr") == 0)
    return reinterpret_cast<PFN_vkVoidFunction>(&ledgerGetDeviceProcAddr);
  if (PFN_vkVoidFunction wrapper = wrapperFor(name)) return wrapper;
  return state().real.getInstanceProcAddr(instance, name);
}

}  // namespace

void ResourceLedger::install(ContextDesc& desc) {
  LedgerState& s = state();
  REQUIRE(desc.getInstanceProcAddr != nullptr);
  REQUIRE(desc.allocator == nullptr);
  RealFunctions& real = s.real;
  if (real.getInstanceProcAddr == nullptr) {
    // The loader's functions: the same for every instance and device of the process.
    real.getInstanceProcAddr = desc.getInstanceProcAddr;
    real.getDeviceProcAddr = desc.getDeviceProcAddr != nullptr
                                 ? desc.getDeviceProcAddr
                                 : reinterpret_cast<PFN_vkGetDeviceProcAddr>(
                                       desc.getInstanceProcAddr(desc.instance, "vkGetDeviceProcAddr"));
    auto load = [&](auto& function, const char* name) {
      function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(
          desc.getInstanceProcAddr(desc.instance, name));
      REQUIRE(function != nullptr);
    };
#define GLINT_LEDGER_LOAD(name)                      \
  load(real.create##name, "vkCreate" #name);         \
  load(real.destroy##name, "vkDestroy" #name);
    GLINT_LEDGER_OBJECTS(GLINT_LEDGER_LOAD)
#undef GLINT_LEDGER_LOAD
    load(real.createComputePipelines, "vkCreateComputePipelines");
    load(real.createGraphicsPipelines, "vkCreateGraphicsPipelines");
    load(real.destroyPipeline, "vkDestroyPipeline");
    load(real.allocateMemory, "vkAllocateMemory");
    load(real.freeMemory, "vkFreeMemory");
    load(real.allocateDescriptorSets, "vkAllocateDescriptorSets");
    load(real.bindImageMemory, "vkBindImageMemory");
    load(real.bindBufferMemory, "vkBindBufferMemory");
    load(real.mapMemory, "vkMapMemory");
    s.callbacks.pfnAllocation = &allocateHost;
    s.callbacks.pfnReallocation = &reallocateHost;
    s.callbacks.pfnFree = &freeHost;
  }
  desc.allocator = &s.callbacks;
  desc.getInstanceProcAddr = &ledgerGetInstanceProcAddr;
  desc.getDeviceProcAddr = &ledgerGetDeviceProcAddr;
}

LedgerSnapshot ResourceLedger::snapshot() const {
  LedgerState& s = state();
  std::lock_guard lock(s.mutex);
  return s.counts;
}

void ResourceLedger::failAfter(Failure kind, uint64_t successes) {
  LedgerState& s = state();
  std::lock_guard lock(s.mutex);
  s.failing = kind;
  s.successesLeft = successes;
  s.injected = 0;
}

void ResourceLedger::failNothing() { failAfter(Failure::none, 0); }

uint64_t ResourceLedger::injectedFailures() const {
  LedgerState& s = state();
  std::lock_guard lock(s.mutex);
  return s.injected;
}

bool ResourceLedger::wraps(const char* name) { return wrapperFor(name) != nullptr; }

const VkAllocationCallbacks* ResourceLedger::callbacks() const { return &state().callbacks; }

ResourceLedger& ledger() {
  static ResourceLedger instance;
  return instance;
}

uint32_t sweepFailures(Failure kind, const std::function<Status()>& attempt) {
  constexpr uint64_t kMostFailurePoints = 100000;  // a bound, so that a retry loop cannot hang the test
  ResourceLedger& l = ledger();
  // The driver reports the out-of-memory errors it returns when its allocations fail.
  std::optional<ToleratedMessages> driverReports;
  if (kind == Failure::hostAllocation) driverReports.emplace(std::vector<std::string>{"VK_ERROR_OUT_OF_HOST_MEMORY"});
  uint32_t failures = 0;
  for (uint64_t successes = 0; successes < kMostFailurePoints; ++successes) {
    const LedgerSnapshot before = l.snapshot();
    l.failAfter(kind, successes);
    const Status status = attempt();
    const uint64_t injected = l.injectedFailures();
    l.failNothing();
    const LedgerSnapshot after = l.snapshot();
    INFO("failure injected after " << successes << " successes; status: " << status.message());
    INFO("left behind: " << after.differenceFrom(before));
    CHECK(after == before);
    if (status.ok()) {
      if (injected == 0) return failures;  // nothing left to fail
      continue;                             // it survived the failure (a fallback): fine
    }
    ++failures;
    CHECK(injected > 0);  // it failed because of the injected failure, not for another reason
    CHECK_FALSE(status.message().empty());
    const bool namesResult = status.message().find("VK_ERROR_") != std::string::npos;
    CHECK((namesResult || status.code() == ErrorCode::outOfMemory));
    if (after != before || injected == 0) return failures;  // stop at the first broken failure point
  }
  FAIL("still failing after " << kMostFailurePoints << " failure points");
  return failures;
}

ProcessMemory processMemory() {
  ProcessMemory memory;
  long pages = 0, resident = 0;
  if (FILE* file = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(file, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(file);
  }
  memory.resident = int64_t(resident) * sysconf(_SC_PAGESIZE);
#ifdef GLINT_TEST_ASAN
  memory.heap = int64_t(__sanitizer_get_current_allocated_bytes());
#else
  const struct mallinfo2 info = mallinfo2();
  memory.heap = int64_t(info.uordblks + info.hblkhd);
#endif
  return memory;
}

void expectFlatResources(HeadlessDevice& device, uint32_t cycles, std::optional<MemoryBounds> bounds,
                         const std::function<Status()>& cycle) {
  ResourceLedger& l = ledger();
  const LedgerSnapshot start = l.snapshot();
  const uint32_t warmUp = std::max(1u, cycles / 10);
  // lavapipe frees a destroyed pipeline's compiled shader only on its queue thread, when a later
  // submission arrives (an engine makes one every frame): without them, a thousand pipelines keep
  // 100 MB until the device goes. Before a measurement, two in a row, so the first one's frees are done.
  // Every 10 cycles, so that the malloc arena reaches its peak (the shaders waiting for that free) within
  // the warm-up: with 50, a WaveSim cycle's arena was still growing after it, and resident memory rose
  // by about 20 MB over the measured cycles while the heap in use stayed flat (no leak: in a separate
  // run of 3000 cycles it stopped growing after the first 500).
  constexpr uint32_t kSettleEvery = 10;
  auto settle = [&](int submissions) {
    for (int i = 0; i < submissions; ++i) GLINT_REQUIRE_OK(device.submit([](VkCommandBuffer) {}));
  };
  ProcessMemory afterWarmUp;
  for (uint32_t i = 0; i < cycles; ++i) {
    const Status status = cycle();
    if (i + 1 == warmUp || i + 1 == cycles)
      settle(2);
    else if ((i + 1) % kSettleEvery == 0)
      settle(1);
    const LedgerSnapshot now = l.snapshot();
    if (!status.ok() || now != start) {
      INFO("cycle " << i << ": " << status.message());
      INFO("left behind: " << now.differenceFrom(start));
      REQUIRE(status.ok());
      REQUIRE(now == start);
    }
    if (i + 1 == warmUp) afterWarmUp = processMemory();
  }
  if (!bounds) return;
  const ProcessMemory end = processMemory();
  const int64_t heapGrowth = end.heap - afterWarmUp.heap;
  const int64_t residentGrowth = end.resident - afterWarmUp.resident;
  INFO("over " << cycles - warmUp << " cycles after " << warmUp << " warm-up cycles: heap grew by " << heapGrowth
               << " bytes (bound " << bounds->heap << "), resident memory by " << residentGrowth << " bytes (bound "
               << bounds->resident << ")");
  CHECK(heapGrowth <= bounds->heap);
#ifndef GLINT_TEST_ASAN
  CHECK(residentGrowth <= bounds->resident);
#endif
}

}  // namespace glint::test
