// WaveSim's contract at its edges: bad descriptions and bad calls are clear errors (or documented
// clamps), a failed create leaves nothing behind, the non-finite guard, and the frame-time accumulator.
#include <glint/reference/wave.h>
#include <glint/wave_sim.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "context_state.h"
#include "sync.h"
#include "gpu.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

void expectError(const WaveSimDesc& desc, ErrorCode code, std::initializer_list<const char*> fragments) {
  Result<WaveSim> sim = WaveSim::create(test::context(), desc);
  REQUIRE_FALSE(sim.ok());
  INFO(sim.message());
  CHECK(sim.status().code() == code);
  for (const char* fragment : fragments) CHECK(sim.message().find(fragment) != std::string::npos);
}

void expectError(const Status& status, std::initializer_list<const char*> fragments,
                 ErrorCode code = ErrorCode::invalidArgument) {
  REQUIRE_FALSE(status.ok());
  INFO(status.message());
  CHECK(status.code() == code);
  for (const char* fragment : fragments) CHECK(status.message().find(fragment) != std::string::npos);
}

// Counts the host allocations Vulkan makes through the callbacks and fails the n-th one on request.
struct CountingAllocator {
  int64_t live = 0;
  int64_t calls = 0;
  int64_t failAt = -1;
  VkAllocationCallbacks callbacks{};

  struct Header {
    size_t size;
    size_t offset;
  };

  static void* allocate(void* user, size_t size, size_t alignment, VkSystemAllocationScope) {
    auto* self = static_cast<CountingAllocator*>(user);
    if (self->calls++ == self->failAt) return nullptr;
    alignment = std::max(alignment, alignof(Header));
    const size_t offset = ((sizeof(Header) + alignment - 1) / alignment) * alignment;
    auto* base = static_cast<char*>(std::malloc(size + offset));
    if (base == nullptr) return nullptr;
    char* user_pointer = base + offset;
    reinterpret_cast<Header*>(user_pointer)[-1] = {size, offset};
    ++self->live;
    return user_pointer;
  }
  static void release(void* user, void* memory) {
    if (memory == nullptr) return;
    auto* self = static_cast<CountingAllocator*>(user);
    const Header header = static_cast<Header*>(memory)[-1];
    std::free(static_cast<char*>(memory) - header.offset);
    --self->live;
  }
  static void* reallocate(void* user, void* original, size_t size, size_t alignment, VkSystemAllocationScope scope) {
    if (original == nullptr) return allocate(user, size, alignment, scope);
    if (size == 0) {
      release(user, original);
      return nullptr;
    }
    void* fresh = allocate(user, size, alignment, scope);
    if (fresh == nullptr) return nullptr;
    std::memcpy(fresh, original, std::min(size, static_cast<Header*>(original)[-1].size));
    release(user, original);
    return fresh;
  }

  CountingAllocator() {
    callbacks.pUserData = this;
    callbacks.pfnAllocation = &allocate;
    callbacks.pfnReallocation = &reallocate;
    callbacks.pfnFree = &release;
  }
};

}  // namespace

TEST_CASE("WaveSim rejects bad descriptions with messages that name the field and value", "[wave][errors]") {
  test::GpuTest gpu;
  const uint32_t maxSize = test::context().limits().maxImageDimension2D;
  WaveSimDesc desc;
  desc.width = 0;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.width = 0", "from 2 to"});
  desc = {};
  desc.height = 1;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.height = 1"});
  desc = {};
  desc.width = maxSize + 1;
  expectError(desc, ErrorCode::invalidArgument, {("WaveSimDesc.width = " + std::to_string(maxSize + 1)).c_str(),
                                                 std::to_string(maxSize).c_str(), "maxImageDimension2D"});

  desc = {};
  desc.courantSquared = 0.6f;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.courantSquared = 0.6", "largest allowed value is 0.5"});
  desc.courantSquared = -0.1f;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.courantSquared = -0.1"});
  desc.courantSquared = kNaN;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.courantSquared = nan"});

  // k from physics: (4 / (60 * 0.05))^2 = 1.78; c <= sqrt(0.5) * 0.05 * 60 = 2.12 m/s, or rate >= 113 Hz.
  desc = {};
  desc.waveSpeed = 4.0f;
  desc.cellSize = 0.05f;
  desc.stepRate = 60.0f;
  expectError(desc, ErrorCode::invalidArgument,
              {"k = (waveSpeed / (stepRate * cellSize))^2 = (4 / (60 * 0.05))^2 = 1.77778", "stability bound 0.5",
               "largest allowed waveSpeed is 2.12132 m/s", "113.137 Hz", "raiseStepRateForStability"});

  const struct {
    float WaveSimDesc::*field;
    const char* name;
    float value;
  } floats[] = {{&WaveSimDesc::cellSize, "WaveSimDesc.cellSize = nan", kNaN},
                {&WaveSimDesc::cellSize, "WaveSimDesc.cellSize = 0", 0.0f},
                {&WaveSimDesc::waveSpeed, "WaveSimDesc.waveSpeed = nan", kNaN},
                {&WaveSimDesc::waveSpeed, "WaveSimDesc.waveSpeed = inf", kInf},
                {&WaveSimDesc::dampingPerSecond, "WaveSimDesc.dampingPerSecond = nan", kNaN},
                {&WaveSimDesc::dampingPerSecond, "WaveSimDesc.dampingPerSecond = -1", -1.0f},
                {&WaveSimDesc::stepRate, "WaveSimDesc.stepRate = nan", kNaN},
                {&WaveSimDesc::stepRate, "WaveSimDesc.stepRate = inf", kInf},
                {&WaveSimDesc::stepRate, "WaveSimDesc.stepRate = 0", 0.0f}};
  for (const auto& f : floats) {
    desc = {};
    desc.*f.field = f.value;
    expectError(desc, ErrorCode::invalidArgument, {f.name});
  }

  desc = {};
  desc.edges.xMin = WaveBoundary::periodic;
  expectError(desc, ErrorCode::invalidArgument, {"xMin = periodic", "xMax = reflective", "both edges"});
  desc = {};
  desc.edges.yMax = WaveBoundary::absorbing;
  desc.height = 2;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.height = 2", "absorbing", "3 cells"});
  desc = {};
  desc.edges = WaveEdges::all(WaveBoundary::sponge);
  desc.width = 20;
  desc.spongeWidth = 11;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.spongeWidth = 11", "width 20"});
  desc.spongeWidth = 4;
  desc.spongeStrength = kNaN;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.spongeStrength = nan"});
  desc = {};
  desc.edges.xMax = static_cast<WaveBoundary>(9);
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.edges.xMax = 9"});

  desc = {};
  desc.framesInFlight = 0;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.framesInFlight = 0"});
  desc = {};
  desc.maxStepsPerFrame = 0;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.maxStepsPerFrame = 0"});
  desc = {};
  desc.substepsPerDispatch = 9;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.substepsPerDispatch = 9", "0 (automatic) to 8"});
  desc = {};
  desc.substepsPerDispatch = 5;
  desc.blockedKernel = WaveBlockedKernel::sharedTiles;
  expectError(desc, ErrorCode::invalidArgument,
              {"WaveSimDesc.substepsPerDispatch = 5 with blockedKernel = sharedTiles", "at most 4 steps a dispatch"});
  desc = {};
  desc.blendFormat = VK_FORMAT_R8_UNORM;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.blendFormat = 9"});
  desc = {};
  desc.publishedState.layout = VK_IMAGE_LAYOUT_UNDEFINED;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.publishedState.layout = 0"});
  desc = {};
  desc.publishedState = kTransferSource;  // the surface is handed out to be sampled, not copied
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.publishedState.layout = 6", "READ_ONLY_OPTIMAL"});
  desc = {};
  desc.publishedState.access = VK_ACCESS_2_NONE;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.publishedState.access = 0", "the surface"});

  // The largest grid the device allows is fine, in either direction.
  desc = {};
  desc.width = maxSize;
  desc.height = 2;
  GLINT_REQUIRE_OK(WaveSim::create(test::context(), desc));
}

TEST_CASE("on a compute-only queue family, graphics stages and the blend target are refused by name", "[wave][errors]") {
  test::GpuTest gpu;
  test::ComputeOnlyQueue computeOnly;
  const uint32_t family = test::context().queueFamilyIndex();
  WaveSimDesc desc;  // publishedState: sampled by the vertex and fragment stages
  expectError(desc, ErrorCode::invalidArgument,
              {"WaveSimDesc.publishedState.stages = 0x88", "graphics stages (0x88)",
               ("queue family " + std::to_string(family) + ", glint's").c_str(), "kSampledByCompute"});
  desc.publishedState.stages |= VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;  // one graphics stage is enough
  expectError(desc, ErrorCode::invalidArgument, {"graphics stages (0x88)"});
  desc.publishedState = kSampledByCompute;
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.blendFormat = 76", "drawn into", "has no graphics"});

  // What a compute queue may name passes, on the real device (nothing is recorded here).
  desc.blendFormat = VK_FORMAT_UNDEFINED;
  desc.publishedState.stages = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                               VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  GLINT_REQUIRE_OK(WaveSim::create(test::context(), desc));
  const detail::ContextState& computeFamily = test::context().state();  // narrowed by computeOnly
  detail::ContextState graphicsFamily = computeFamily;
  graphicsFamily.queueFlags |= VK_QUEUE_GRAPHICS_BIT;
  for (VkPipelineStageFlags2 stages :
       {VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_2_BOTTOM_OF_PIPE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
        VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_PIPELINE_STAGE_2_CLEAR_BIT,
        VK_PIPELINE_STAGE_2_RESOLVE_BIT, VK_PIPELINE_STAGE_2_CONDITIONAL_RENDERING_BIT_EXT,
        VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR, VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR}) {
    INFO("stages " << stages);
    CHECK(detail::queueStagesProblem(computeFamily, stages, "state").empty());
  }
  // ... and every graphics stage is named, on its own.
  for (VkPipelineStageFlags2 stages :
       {VK_PIPELINE_STAGE_2_VERTEX_INPUT_BIT, VK_PIPELINE_STAGE_2_GEOMETRY_SHADER_BIT,
        VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT,
        VK_PIPELINE_STAGE_2_PRE_RASTERIZATION_SHADERS_BIT, VK_PIPELINE_STAGE_2_MESH_SHADER_BIT_EXT}) {
    INFO("stages " << stages);
    CHECK(detail::queueStagesProblem(computeFamily, stages | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, "state")
              .find("names graphics stages") != std::string::npos);
    CHECK(detail::queueStagesProblem(graphicsFamily, stages, "state").empty());
  }
}

TEST_CASE("WaveSim's blocked kernel: a bad value is named, and the shared tiles need their shared memory", "[wave][errors]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.substepsPerDispatch = 2;
  desc.blockedKernel = static_cast<WaveBlockedKernel>(3);
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.blockedKernel = 3", "sharedTiles (2)"});

  // A Context whose device reports the Vulkan minimum of compute shared memory, 16384 bytes: the tiles
  // need 21168. Only an explicit sharedTiles fails; automatic then takes the strips.
  Result<Context> small = Context::create(test::device().contextDesc());
  GLINT_REQUIRE_OK(small);
  small->state().properties.limits.maxComputeSharedMemorySize = 16384;
  desc.blockedKernel = WaveBlockedKernel::sharedTiles;
  {
    Result<WaveSim> sim = WaveSim::create(small.value(), desc);
    REQUIRE_FALSE(sim.ok());
    INFO(sim.message());
    CHECK(sim.status().code() == ErrorCode::missingFeature);
    for (const char* fragment : {"WaveSimDesc.blockedKernel = sharedTiles", "21168 bytes", "has 16384", "registerStrips"})
      CHECK(sim.message().find(fragment) != std::string::npos);
  }
  desc.substepsPerDispatch = 1;  // no blocking: the kernel is not used, so nothing is missing
  GLINT_REQUIRE_OK(WaveSim::create(small.value(), desc));
  // What automatic resolves to: the strips on this CPU device, and as a GPU would report it, the tiles
  // when their shared memory is there and the strips when it is not.
  auto resolved = [&](Context& context) {
    Result<WaveSim> sim = WaveSim::create(context, desc);
    REQUIRE(sim.ok());
    CHECK(sim->substepsPerDispatch() == 2);
    return sim->blockedKernel();
  };
  desc.substepsPerDispatch = 2;
  desc.blockedKernel = WaveBlockedKernel::automatic;
  CHECK(resolved(small.value()) == WaveBlockedKernel::registerStrips);
  small->state().properties.deviceType = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  CHECK(resolved(small.value()) == WaveBlockedKernel::registerStrips);
  small->state().properties.limits.maxComputeSharedMemorySize = 21168;
  CHECK(resolved(small.value()) == WaveBlockedKernel::sharedTiles);
  desc.blockedKernel = WaveBlockedKernel::registerStrips;  // an explicit choice stands
  CHECK(resolved(small.value()) == WaveBlockedKernel::registerStrips);
  Result<WaveSim> plain = WaveSim::create(test::context(), WaveSimDesc{});
  REQUIRE(plain.ok());
  CHECK(plain->substepsPerDispatch() == 1);  // automatic: one step a dispatch
}

TEST_CASE("WaveSim's strip rows: a bad value is named; automatic takes the tallest strips that keep every thread busy", "[wave][errors]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.stripRows = 100;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.stripRows = 100", "0 (automatic), 64, 128 or 256"});
  desc.substepsPerDispatch = 2;  // checked whether or not the strips run
  desc.stripRows = 32;
  expectError(desc, ErrorCode::invalidArgument, {"WaveSimDesc.stripRows = 32"});

  // One workgroup of strips across (128 columns); automatic wants two workgroups a host thread.
  const uint32_t threads = std::max(1u, std::thread::hardware_concurrency());
  auto rows = [&](Context& context, uint32_t height, uint32_t stripRows = 0) {
    WaveSimDesc tall;
    tall.width = 128;
    tall.height = height;
    tall.substepsPerDispatch = 2;
    tall.blockedKernel = WaveBlockedKernel::registerStrips;
    tall.stripRows = stripRows;
    Result<WaveSim> sim = WaveSim::create(context, tall);
    REQUIRE(sim.ok());
    return sim->stripRows();
  };
  CHECK(rows(test::context(), 256 * 2 * threads) == 256);
  CHECK(rows(test::context(), 256 * (2 * threads - 1)) == 128);  // 2 x threads - 1 workgroups of 256 rows
  CHECK(rows(test::context(), 128 * (2 * threads - 1)) == 64);
  CHECK(rows(test::context(), 16) == 64);                         // the fewest when nothing is enough
  CHECK(rows(test::context(), 16, 256) == 256);                   // an explicit choice stands
  // On a device that is not a CPU: the shortest (unmeasured there).
  Result<Context> gpuLike = Context::create(test::device().contextDesc());
  GLINT_REQUIRE_OK(gpuLike);
  gpuLike->state().properties.deviceType = VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU;
  CHECK(rows(gpuLike.value(), 256 * 2 * threads) == 64);
  // Without the strips there are no rows: one step a dispatch, or the tiles.
  Result<WaveSim> oneStep = WaveSim::create(test::context(), WaveSimDesc{});
  REQUIRE(oneStep.ok());
  CHECK(oneStep->stripRows() == 0);
  desc = {};
  desc.substepsPerDispatch = 2;
  desc.blockedKernel = WaveBlockedKernel::sharedTiles;
  Result<WaveSim> tiles = WaveSim::create(test::context(), desc);
  REQUIRE(tiles.ok());
  CHECK(tiles->stripRows() == 0);
}

TEST_CASE("WaveSim refuses what the device's descriptor limits cannot bind and names the limit", "[wave][errors]") {
  test::GpuTest gpu;
  // A Context whose device reports Vulkan's minimum of 4 storage images per stage: the blocked step
  // binds 6 and the disturbance pass with a blend image 5.
  Result<Context> small = Context::create(test::device().contextDesc());
  GLINT_REQUIRE_OK(small);
  small->state().properties.limits.maxPerStageDescriptorStorageImages = 4;
  auto refused = [&](const WaveSimDesc& desc, ErrorCode code, std::initializer_list<const char*> fragments) {
    Result<WaveSim> sim = WaveSim::create(small.value(), desc);
    REQUIRE_FALSE(sim.ok());
    INFO(sim.message());
    CHECK(sim.status().code() == code);
    for (const char* fragment : fragments) CHECK(sim.message().find(fragment) != std::string::npos);
  };
  WaveSimDesc desc;
  desc.width = desc.height = 16;
  desc.substepsPerDispatch = 2;
  refused(desc, ErrorCode::missingFeature, {"substepsPerDispatch > 1", "needs 6 storage images", "allows 4"});
  desc.substepsPerDispatch = 1;
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  refused(desc, ErrorCode::missingFeature, {"blendFormat", "needs 5 storage images", "allows 4"});
  desc.blendFormat = VK_FORMAT_UNDEFINED;
  GLINT_REQUIRE_OK(WaveSim::create(small.value(), desc));
  small->state().properties.limits.maxPerStageDescriptorStorageImages = 6;
  desc.substepsPerDispatch = 2;
  GLINT_REQUIRE_OK(WaveSim::create(small.value(), desc));

  // The footprint ring is one storage buffer: (64 drops + 2 x 4 bodies) x 32 bytes x 2 frames = 4608.
  desc = WaveSimDesc{};
  desc.width = desc.height = 16;
  small->state().properties.limits.maxStorageBufferRange = 4607;
  refused(desc, ErrorCode::invalidArgument,
          {"maxDropsPerFrame = 64", "maxBodies = 4", "framesInFlight = 2", "4608 bytes", "maxStorageBufferRange is 4607"});
  small->state().properties.limits.maxStorageBufferRange = 4608;
  GLINT_REQUIRE_OK(WaveSim::create(small.value(), desc));
  // Periodic edges on both axes land each footprint up to 9 times.
  desc.edges = WaveEdges::all(WaveBoundary::periodic);
  refused(desc, ErrorCode::invalidArgument, {"with 9 copies", "41472 bytes"});
}

TEST_CASE("WaveSim can raise its step rate to stay stable, when asked", "[wave][errors]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.waveSpeed = 4.0f;
  desc.cellSize = 0.05f;
  desc.stepRate = 60.0f;
  desc.raiseStepRateForStability = true;
  Result<WaveSim> sim = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(sim);
  // ceil(sqrt(1.78 / 0.49)) = 2: 120 Hz, k = (4 / (120 * 0.05))^2 = 0.444.
  CHECK(sim->stepRate() == 120.0);
  CHECK(sim->courantSquared() == Approx(4.0 / 9.0).epsilon(1e-6));
  CHECK(sim->courantSquared() <= kSafeCourantSquared);
}

TEST_CASE("a failed WaveSim::create leaves nothing allocated", "[wave][errors]") {
  // A device of its own without the validation layer, which reports every VK_ERROR_OUT_OF_HOST_MEMORY
  // (here on purpose); the allocation count below is the check.
  Result<HeadlessDevice> device = HeadlessDevice::create({});
  GLINT_REQUIRE_OK(device);
  CountingAllocator counter;
  ContextDesc contextDesc = device->contextDesc();
  contextDesc.allocator = &counter.callbacks;
  Result<Context> context = Context::create(contextDesc);
  GLINT_REQUIRE_OK(context);
  WaveSimDesc desc;
  desc.width = 40;
  desc.height = 24;
  desc.edges = WaveEdges::all(WaveBoundary::absorbing);
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  // Fail each host allocation Vulkan makes during create in turn, until create succeeds.
  int failures = 0;
  for (int64_t failAt = 0;; ++failAt) {
    counter.calls = 0;
    counter.failAt = failAt;
    Result<WaveSim> sim = WaveSim::create(context.value(), desc);
    if (sim.ok()) break;
    ++failures;
    INFO("allocation " << failAt << " failed: " << sim.message());
    REQUIRE(sim.status().code() == ErrorCode::outOfMemory);
    REQUIRE(counter.live == 0);
    REQUIRE(failAt < 10000);
  }
  counter.failAt = -1;
  std::printf("WaveSim::create failed cleanly at each of its %d host allocations\n", failures);
  CHECK(failures > 10);
  CHECK(counter.live == 0);  // the successful one was destroyed at the end of its scope too
}

TEST_CASE("WaveSim rejects bad calls: masks, drops, bodies and states that do not fit", "[wave][errors]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = 32;
  desc.height = 20;
  desc.maxDropsPerFrame = 2;
  desc.maxBodies = 1;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();

  std::vector<uint8_t> mask(32 * 19);
  expectError(sim.setObstacles(mask), {"608 bytes", "32 x 20", "640"});
  expectError(sim.addDrop({-0.5f, 3.0f, 2.0f, 0.1f}), {"(-0.5, 3)", "outside the 32 x 20 grid"});
  expectError(sim.addDrop({10.0f, 20.5f, 2.0f, 0.1f}), {"(10, 20.5)", "outside"});
  expectError(sim.addDrop({kNaN, 3.0f, 2.0f, 0.1f}), {"not finite"});
  expectError(sim.addDrop({3.0f, 3.0f, 0.0f, 0.1f}), {"radius = 0"});
  expectError(sim.addDrop({3.0f, 3.0f, 2.0f, kInf}), {"amplitude = inf"});
  GLINT_REQUIRE_OK(sim.addDrop({32.0f, 20.0f, 2.0f, 0.1f}));  // the far corner is still in the grid
  GLINT_REQUIRE_OK(sim.addDrop({0.0f, 0.0f, 2.0f, 0.1f}));
  expectError(sim.addDrop({5.0f, 5.0f, 2.0f, 0.1f}), {"2 drops already queued", "maxDropsPerFrame = 2"});
  expectError(sim.setBody(1, {}), {"index = 1", "maxBodies = 1"});
  expectError(sim.setBody(0, {5.0f, 5.0f, kNaN, 3.0f, 1.0f, 0.1f}), {"heading = nan"});
  expectError(sim.setBody(0, {5.0f, 5.0f, 0.0f, 0.0f, 1.0f, 0.1f}), {"halfLength = 0"});
  expectError(sim.setBody(0, {50.0f, 5.0f, 0.0f, 2.0f, 1.0f, 0.1f}), {"(50, 5)", "outside"});
  expectError(sim.removeBody(3), {"index = 3"});
  std::vector<float> heights(32 * 20, 0.0f);
  expectError(sim.setState(std::span(heights).first(100)), {"100 heights", "640"});
  heights[45] = kNaN;
  expectError(sim.setState(heights), {"height[45]", "cell 13, 1", "nan"});
  heights[45] = 0.0f;
  expectError(sim.setState(heights, std::span(heights).first(3)), {"3 previous heights"});

  WaveObstacleImage image;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.image"});
  image.image = sim.surface().image;  // any handle: the checks come first
  image.format = VK_FORMAT_R32_SFLOAT;
  image.width = 32;
  image.height = 20;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.format = 100", "one-byte"},
              ErrorCode::unsupportedFormat);
  image.format = VK_FORMAT_R8_UNORM;
  // Wrong format, usage or size: refused before anything is recorded (the command buffer is null, so a
  // single recorded command would crash).
  image.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.usage = 6", "TRANSFER_SRC"});
  image.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  image.width = 31;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"31 x 20", "the grid is 32 x 20"});
  image.width = 32;
  image.height = 40;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"32 x 40", "the grid is 32 x 20"});
  image.height = 20;
  image.state.layout = VK_IMAGE_LAYOUT_UNDEFINED;
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.state.layout = 0"});
  image.state = kTransferSource;
  image.state.stages = VK_PIPELINE_STAGE_2_NONE;  // handed back to no stage
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.state.stages = 0"});
  // Handed back from TRANSFER_SRC_OPTIMAL to GENERAL: that transition is a write no access would see.
  image.state = {VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE};
  expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image), {"WaveObstacleImage.state.access = 0", "from layout 6 to 1"});
  {
    test::ComputeOnlyQueue computeOnly;
    image.state = {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                   VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};
    expectError(sim.recordObstacleCopy(VK_NULL_HANDLE, image),
                {"WaveObstacleImage.state.stages = 0x80", "graphics stages (0x80)", "has no graphics"});
  }

  // The object still works after all that: the two queued drops land.
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { CHECK(sim.record(cmd, kNaN) == 0); }));
  CHECK(test::maxAbs(test::readState(sim).current) > 0.05);
}

TEST_CASE("a non-finite cell is reset to 0, counted once on the GPU, and does not spread", "[wave][guard]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = 40;
  desc.height = 30;
  desc.courantSquared = 0.3f;
  desc.edges = {WaveBoundary::absorbing, WaveBoundary::reflective, WaveBoundary::sponge, WaveBoundary::fixed};
  desc.spongeWidth = 5;
  desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  reference::WaveReference cpu(test::referenceParameters(sim, desc));
  std::vector<float> h = test::randomField(desc.width, desc.height, 21, 1.0f);
  GLINT_REQUIRE_OK(sim.setState(h));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 0); }));

  // Bad values straight into the state: a NaN inside, an infinity on the absorbing edge.
  const size_t inside = 10 * desc.width + 12, onEdge = 17 * desc.width + 0;
  std::vector<float> bad = h;
  bad[inside] = std::numeric_limits<float>::quiet_NaN();
  bad[onEdge] = -std::numeric_limits<float>::infinity();
  const WaveStateImages images = sim.stateImages();
  ImageRegion region;
  region.image = images.current;
  region.format = images.format;
  region.width = desc.width;
  region.height = desc.height;
  region.state = images.state;
  GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(bad)), images.state));
  cpu.setState(bad, h);

  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 3); }));
  cpu.step(3);
  test::HeightField field = test::readState(sim);
  for (size_t i = 0; i < field.current.size(); ++i) {
    REQUIRE(std::isfinite(field.current[i]));
    REQUIRE(std::isfinite(field.previous[i]));
  }
  CHECK(sim.nonFiniteCellsWhenIdle() == 2);
  CHECK(cpu.nonFiniteCells() == 2);
  CHECK(test::maxAbsDifference(field.current, cpu.heights()) == 0);
  CHECK(test::maxAbs(field.current) < 2.0);  // no blow-up where the bad values were

  // An infinity drawn into the blend image is caught the same way.
  const WaveBlendTarget target = sim.blendTarget();
  std::vector<uint16_t> splash(desc.width * desc.height, 0);
  splash[5 * desc.width + 30] = 0x7C00;  // +inf in fp16
  region.image = target.image;
  region.format = target.format;
  region.state = target.state;
  GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(splash)), target.state));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 2); }));
  field = test::readState(sim);
  for (float v : field.current) REQUIRE(std::isfinite(v));
  CHECK(sim.nonFiniteCellsWhenIdle() == 3);

  // The frame-loop query lags by framesInFlight records and never stalls.
  CHECK(sim.nonFiniteCells() < 3);
  for (uint32_t i = 0; i < desc.framesInFlight; ++i)
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 0); }));
  CHECK(sim.nonFiniteCells() == 3);
}

namespace {

struct Messages {
  std::vector<std::string> texts;
  static void receive(MessageSeverity, const char* message, void* user) {
    static_cast<Messages*>(user)->texts.push_back(message);
  }
};

}  // namespace

TEST_CASE("record runs fixed steps from an accumulator, capped per frame", "[wave]") {
  test::GpuTest gpu;
  Messages messages;
  ContextDesc contextDesc = test::device().contextDesc();
  contextDesc.messageCallback = &Messages::receive;
  contextDesc.messageUserData = &messages;
  Result<Context> context = Context::create(contextDesc);
  GLINT_REQUIRE_OK(context);
  WaveSimDesc desc;
  desc.width = 16;
  desc.height = 16;
  desc.stepRate = 60.0f;
  desc.maxStepsPerFrame = 4;
  Result<WaveSim> created = WaveSim::create(context.value(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  // One submit per frame, each complete before the next record: the frames-in-flight rule.
  std::vector<uint32_t> steps;
  auto frame = [&](double seconds) {
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { steps.push_back(sim.record(cmd, seconds)); }));
  };
  for (int i = 0; i < 60; ++i) frame(1.0 / 60.0);   // one each
  for (int i = 0; i < 12; ++i) frame(1.0 / 144.0);  // 144 Hz display
  frame(0.5);                                       // a hitch: capped
  frame(-1.0);                                      // clamped to 0
  frame(std::numeric_limits<double>::infinity());   // clamped to 0
  uint32_t total = 0;
  for (int i = 0; i < 60; ++i) total += steps[i];
  CHECK(total == 60);
  uint32_t at144 = 0;
  for (int i = 60; i < 72; ++i) {
    CHECK(steps[i] <= 1);
    at144 += steps[i];
  }
  CHECK(at144 == 5);  // 12 / 144 s = 5 steps of 1/60 s (0 s left over)
  CHECK(steps[72] == 4);
  CHECK(steps[73] == 0);
  CHECK(steps[74] == 0);
  CHECK(sim.stepsRecorded() == 69);
  CHECK(sim.framesRecorded() == 75);
  REQUIRE(messages.texts.size() == 1);
  CHECK(messages.texts[0].find("maxStepsPerFrame = 4") != std::string::npos);
}

TEST_CASE("a drop is the stated bump and a moving body conserves the volume", "[wave][oracle]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = 64;
  desc.height = 64;
  desc.courantSquared = 0.4f;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();

  // amplitude * (1 - (r / radius)^2)^2, centred on cell (20, 10)'s centre, as a displacement at rest.
  GLINT_REQUIRE_OK(sim.addDrop({20.5f, 10.5f, 4.0f, 0.3f}));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 0); }));
  test::HeightField field = test::readState(sim);
  auto at = [&](const std::vector<float>& v, int x, int y) { return v[size_t(y) * desc.width + x]; };
  CHECK(at(field.current, 20, 10) == Approx(0.3f).epsilon(1e-6));
  CHECK(at(field.current, 22, 10) == Approx(0.3 * 0.75 * 0.75).epsilon(1e-6));  // r = 2
  CHECK(at(field.current, 23, 13) == 0.0f);  // r = sqrt(18) > 4: outside
  CHECK(at(field.current, 24, 10) == 0.0f);  // r = 4: on the rim
  CHECK(field.previous == field.current);    // no velocity
  const double dropVolume = test::sum(field.current);
  CHECK(dropVolume == Approx(0.3 * 3.14159265 * 16 / 3).epsilon(0.02));

  // A boat lowered in, sailing a circle for 120 frames, then lifted out: while it floats the water holds
  // the drop's volume less the boat's; lifted out, exactly the drop's again.
  const WaveBody shape{32.0f, 32.0f, 0.0f, 6.0f, 2.5f, 0.3f};
  const double boatVolume = shape.depth * 3.14159265 * shape.halfLength * shape.halfWidth / 3;
  // One submit per frame: the frame's footprints live in its ring slot until the GPU has run it.
  for (int frame = 0; frame < 120; ++frame) {
    WaveBody pose = shape;
    const float angle = 0.05f * float(frame);
    pose.x = 32.0f + 15.0f * std::cos(angle);
    pose.y = 32.0f + 15.0f * std::sin(angle);
    pose.heading = angle + 1.5707963f;
    GLINT_REQUIRE_OK(sim.setBody(0, pose));
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 2); }));
  }
  field = test::readState(sim);
  const double floating = test::sum(field.current);
  CHECK(test::maxAbs(field.current) > 0.05 * shape.depth);  // it did make waves
  // The discrete footprint holds the ellipse's volume to within the sampling of 6 x 2.5 cells.
  CHECK(dropVolume - floating == Approx(boatVolume).epsilon(0.03));
  GLINT_REQUIRE_OK(sim.removeBody(0));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 2); }));
  field = test::readState(sim);
  const double volume = test::sum(field.current);
  std::printf("moving body: volume %.6g before, %.6g while it floats, %.6g lifted out after 120 moves (boat volume "
              "%.4g, relative change %.2g)\n",
              dropVolume, floating, volume, boatVolume, std::abs(volume - dropVolume) / boatVolume);
  CHECK(std::abs(volume - dropVolume) < 1e-4 * boatVolume);
}

TEST_CASE("setPhysics changes speed and damping at run time, validated like create", "[wave][errors]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = desc.height = 32;
  desc.cellSize = 0.05f;
  desc.waveSpeed = 1.0f;
  desc.stepRate = 60.0f;
  Result<WaveSim> sim = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(sim);
  const float k = sim->courantSquared();
  CHECK(k == Approx(std::pow(1.0 / 60.0 / 0.05, 2.0)));

  GLINT_REQUIRE_OK(sim->setPhysics(0.5f, 2.0f));
  CHECK(sim->courantSquared() == Approx(k / 4.0f));
  CHECK(sim->dampingPerStep() == Approx(std::exp(-2.0 / 60.0)));

  // Over the bound: the same error as create, and nothing changes.
  const Status tooFast = sim->setPhysics(3.0f, 0.0f);
  CHECK(tooFast.code() == ErrorCode::invalidArgument);
  CHECK(tooFast.message().find("stability bound") != std::string::npos);
  CHECK(sim->courantSquared() == Approx(k / 4.0f));
  const Status negative = sim->setPhysics(0.5f, -1.0f);
  CHECK(negative.message().find("dampingPerSecond = -1") != std::string::npos);
  CHECK(sim->dampingPerStep() == Approx(std::exp(-2.0 / 60.0)));

  // The new physics is what the GPU runs: it still matches the reference stepped with it.
  GLINT_REQUIRE_OK(sim->setState(test::randomField(32, 32, 7, 0.1f)));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim->recordSteps(cmd, 20); }));
  desc.waveSpeed = 0.5f;  // the physics it runs now
  desc.dampingPerSecond = 2.0f;
  reference::WaveReference cpu(test::referenceParameters(sim.value(), desc));
  cpu.setState(test::randomField(32, 32, 7, 0.1f));
  cpu.applyDisturbances();
  cpu.step(20);
  CHECK(test::maxAbsDifference(test::readState(sim.value()).current, cpu.heights()) < 1e-6);
}
