// Resource accounting for the tests: what glint holds, counted as it creates and destroys it, and
// failures injected on request.
//
// The ledger sits between glint and the driver. install(desc) gives a ContextDesc counting allocation
// callbacks (host memory the driver allocates for glint's objects) and entry points that count every
// Vulkan object glint creates and destroys, and every byte of device memory it allocates, before
// calling the real functions. The test device's Context is made this way (gpu.cpp), so every GpuTest
// checks at its end that the test left the ledger as it found it, and that every create and destroy
// glint made was given the allocation callbacks of the ContextDesc.
//
// A new object type needs nothing here when it uses glint's helpers and its Vulkan object types are
// already in the table below; a new Vulkan object type is one line in GLINT_LEDGER_OBJECTS (the test
// "every create and destroy glint loads is counted by the ledger" fails until it is there).
#pragma once

#include <glint/context.h>
#include <glint/status.h>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace glint {
class HeadlessDevice;
}

namespace glint::test {

// Vulkan objects created by vkCreate<Name> and destroyed by vkDestroy<Name>, all taking a create info and
// allocation callbacks. Pipelines and device memory are counted by their own wrappers.
#define GLINT_LEDGER_OBJECTS(X) \
  X(Image)                      \
  X(Buffer)                     \
  X(ImageView)                  \
  X(Sampler)                    \
  X(ShaderModule)               \
  X(PipelineLayout)             \
  X(DescriptorSetLayout)        \
  X(DescriptorPool)             \
  X(QueryPool)

enum class ObjectType {
#define GLINT_LEDGER_ENUM(name) name,
  GLINT_LEDGER_OBJECTS(GLINT_LEDGER_ENUM)
#undef GLINT_LEDGER_ENUM
  Pipeline,
  DeviceMemory,
  count
};
const char* toString(ObjectType type);

struct LedgerSnapshot {
  std::array<int64_t, size_t(ObjectType::count)> liveObjects{};
  int64_t deviceMemoryBytes = 0;  // sum of the allocationSize of live VkDeviceMemory
  int64_t hostAllocations = 0;    // live allocations made through the allocation callbacks
  int64_t hostBytes = 0;
  // Create and destroy calls made with allocation callbacks other than the ledger's (or none): each is a
  // place where glint does not forward ContextDesc.allocator.
  int64_t foreignAllocatorCalls = 0;
  // Destroys or frees of a handle the ledger never saw created (a double destroy, or a stray handle).
  int64_t unknownHandles = 0;

  bool operator==(const LedgerSnapshot&) const = default;
  // "VkImage +1, device memory +4096 bytes", or "" when equal.
  std::string differenceFrom(const LedgerSnapshot& before) const;
};

// What the ledger makes fail once a number of successes have passed.
enum class Failure {
  none,
  // Host allocations through the allocation callbacks return null (the driver then reports
  // VK_ERROR_OUT_OF_HOST_MEMORY).
  hostAllocation,
  // Every fallible Vulkan call glint makes through the ledger (vkCreate*, vkAllocateMemory,
  // vkAllocateDescriptorSets, vkBind*Memory, vkMapMemory) returns an error without reaching the
  // driver: VK_ERROR_OUT_OF_DEVICE_MEMORY for memory, VK_ERROR_OUT_OF_POOL_MEMORY for descriptor sets,
  // VK_ERROR_OUT_OF_HOST_MEMORY for the rest.
  vulkanCall,
};

class ResourceLedger {
 public:
  // Makes `desc` count through this ledger: its allocator becomes the ledger's callbacks and its entry
  // points wrap the ones it had (which must be set). Any previous allocator in desc must be null.
  void install(ContextDesc& desc);

  LedgerSnapshot snapshot() const;

  // After `successes` more successes of that kind, every later one fails, until failNothing().
  void failAfter(Failure kind, uint64_t successes);
  void failNothing();
  uint64_t injectedFailures() const;  // since the last failAfter

  // Whether the ledger wraps the device function of that name (e.g. "vkCreateImage").
  static bool wraps(const char* name);
  const VkAllocationCallbacks* callbacks() const;
};

// The one ledger of the process (its wrappers are plain functions, so they find it here).
ResourceLedger& ledger();

// Runs `attempt` with failures of `kind` injected after n = 0, 1, 2, ... successes, until it succeeds
// with nothing injected. Checks that every failed attempt returned an error with a message naming a
// Vulkan result (or outOfMemory) and left the ledger exactly as before. `attempt` creates what it tests
// and destroys it on success before returning its Status. Returns the number of failing attempts: the
// failure points covered.
uint32_t sweepFailures(Failure kind, const std::function<Status()>& attempt);

// Host memory of the whole process. `heap`: bytes in live heap blocks (AddressSanitizer's count, or
// glibc's mallinfo2 for the main arena, where the calling thread's allocations go). `resident`: resident
// bytes from /proc/self/statm (meaningless under AddressSanitizer, whose quarantine keeps freed memory).
struct ProcessMemory {
  int64_t heap = 0;
  int64_t resident = 0;
};
ProcessMemory processMemory();

// How much process memory may grow over a run of cycles. A leak of L bytes per cycle over N cycles
// exceeds `heap` once L * N > heap.
struct MemoryBounds {
  int64_t heap = 0;
  int64_t resident = 0;  // looser: freed memory stays resident in the allocator's free lists
};

// Runs `cycle` (which creates and destroys something on `device`, returning its Status) `cycles` times,
// with an empty submission on `device` every 50 cycles and before each measurement (drivers may free
// destroyed objects only then). Checks that every cycle succeeds and leaves the ledger as it was and,
// when `bounds` are given, that process memory grows by at most them from the end of the first tenth of
// the cycles (the warm-up: allocator pools, caches) to the end. Give no bounds on a device with the
// validation layer: it keeps a few KiB of its own for every pipeline it has seen.
void expectFlatResources(HeadlessDevice& device, uint32_t cycles, std::optional<MemoryBounds> bounds,
                         const std::function<Status()>& cycle);

}  // namespace glint::test
