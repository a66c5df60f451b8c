// glint-bench: how fast each part of glint is, beside what a user would otherwise run (a bare stencil
// shader, the CPU references), on the device at hand. Every figure is the median of several runs after
// a warm-up; GPU work is timed with GPU timestamps; ratios come from the same run, so that a noisy
// machine cannot fake them. Prints a table; --json FILE writes the same figures (examples/bench/README.md,
// "JSON output", lists the keys).
#include <glint/headless.h>
#include <glint/reference/specular_lut.h>
#include <glint/reference/toksvig_mips.h>
#include <glint/reference/wave.h>
#include <glint/specular_lut.h>
#include <glint/toksvig_mip_generator.h>
#include <glint/wave_sim.h>

#include <glint_shaders/bench_bare_step_comp.spv.h>

#include "glint_bench_options.h"
#include "tool_output.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "water/frame_timer.h"
#include "water/pond_frame.h"
#include "water/pond_renderer.h"
#include "water/pond_simulation.h"

namespace {

using glint::tools::appendf;
using glint::tools::jsonString;
using glint::tools::median;
using pond::check;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

template <typename T>
T take(glint::Result<T>&& result, const char* what) {
  if (!result) throw std::runtime_error(std::string(what) + ": " + result.message());
  return std::move(result).value();
}
void take(const glint::Status& status, const char* what) {
  if (!status) throw std::runtime_error(std::string(what) + ": " + status.message());
}

// Memory glint holds: the Context used for the glint objects loads vkAllocateMemory / vkFreeMemory
// through these wrappers, which add up the sizes of live allocations.
PFN_vkGetInstanceProcAddr realGetInstanceProcAddr = nullptr;
PFN_vkGetDeviceProcAddr realGetDeviceProcAddr = nullptr;
PFN_vkAllocateMemory realAllocateMemory = nullptr;
PFN_vkFreeMemory realFreeMemory = nullptr;
PFN_vkCreateComputePipelines realCreateComputePipelines = nullptr;
// --startup-threads 2 creates objects on two threads at once, so the wrappers lock the ledger, and each
// thread keeps its own count: an object's bytes are the difference across its create() on one thread.
// Unsigned arithmetic: a free on another thread moves that thread's count, never this one's.
std::mutex ledgerMutex;
std::vector<std::pair<VkDeviceMemory, VkDeviceSize>> liveAllocations;
thread_local VkDeviceSize liveBytes = 0;
// Start-up is mostly pipeline compilation on lavapipe: the same wrapper counts and times it (summed over
// threads).
std::atomic<uint32_t> pipelinesCreated{0};
std::atomic<int64_t> pipelineNanoseconds{0};
thread_local uint32_t threadPipelines = 0;  // this thread's share of the two
thread_local int64_t threadPipelineNanoseconds = 0;
double pipelineMs() { return double(pipelineNanoseconds.load()) * 1e-6; }

VKAPI_ATTR VkResult VKAPI_CALL countingCreateComputePipelines(VkDevice device, VkPipelineCache cache, uint32_t count,
                                                              const VkComputePipelineCreateInfo* infos,
                                                              const VkAllocationCallbacks* allocator, VkPipeline* pipelines) {
  const Clock::time_point start = Clock::now();
  const VkResult result = realCreateComputePipelines(device, cache, count, infos, allocator, pipelines);
  const int64_t nanoseconds = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
  pipelineNanoseconds += nanoseconds;
  pipelinesCreated += count;
  threadPipelineNanoseconds += nanoseconds;
  threadPipelines += count;
  return result;
}

VKAPI_ATTR VkResult VKAPI_CALL countingAllocateMemory(VkDevice device, const VkMemoryAllocateInfo* info,
                                                      const VkAllocationCallbacks* allocator, VkDeviceMemory* memory) {
  const VkResult result = realAllocateMemory(device, info, allocator, memory);
  if (result == VK_SUCCESS) {
    const std::lock_guard<std::mutex> lock(ledgerMutex);
    liveAllocations.emplace_back(*memory, info->allocationSize);
    liveBytes += info->allocationSize;
  }
  return result;
}
VKAPI_ATTR void VKAPI_CALL countingFreeMemory(VkDevice device, VkDeviceMemory memory, const VkAllocationCallbacks* allocator) {
  const std::lock_guard<std::mutex> lock(ledgerMutex);
  for (size_t i = 0; i < liveAllocations.size(); ++i)
    if (liveAllocations[i].first == memory) {
      liveBytes -= liveAllocations[i].second;
      liveAllocations.erase(liveAllocations.begin() + std::ptrdiff_t(i));
      break;
    }
  realFreeMemory(device, memory, allocator);
}
PFN_vkVoidFunction intercept(const char* name) {
  if (std::string(name) == "vkAllocateMemory") return reinterpret_cast<PFN_vkVoidFunction>(&countingAllocateMemory);
  if (std::string(name) == "vkFreeMemory") return reinterpret_cast<PFN_vkVoidFunction>(&countingFreeMemory);
  if (std::string(name) == "vkCreateComputePipelines")
    return reinterpret_cast<PFN_vkVoidFunction>(&countingCreateComputePipelines);
  return nullptr;
}
VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL countingGetDeviceProcAddr(VkDevice device, const char* name) {
  if (PFN_vkVoidFunction f = intercept(name)) return f;
  return realGetDeviceProcAddr(device, name);
}
VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL countingGetInstanceProcAddr(VkInstance instance, const char* name) {
  if (PFN_vkVoidFunction f = intercept(name)) return f;
  if (std::string(name) == "vkGetDeviceProcAddr") return reinterpret_cast<PFN_vkVoidFunction>(&countingGetDeviceProcAddr);
  return realGetInstanceProcAddr(instance, name);
}

glint::Context createCountingContext(glint::HeadlessDevice& gpu) {
  glint::ContextDesc desc = gpu.contextDesc();
  realGetInstanceProcAddr = gpu.getInstanceProcAddr();
  realGetDeviceProcAddr = gpu.getDeviceProcAddr();
  realAllocateMemory = reinterpret_cast<PFN_vkAllocateMemory>(realGetDeviceProcAddr(gpu.device(), "vkAllocateMemory"));
  realFreeMemory = reinterpret_cast<PFN_vkFreeMemory>(realGetDeviceProcAddr(gpu.device(), "vkFreeMemory"));
  realCreateComputePipelines =
      reinterpret_cast<PFN_vkCreateComputePipelines>(realGetDeviceProcAddr(gpu.device(), "vkCreateComputePipelines"));
  desc.getInstanceProcAddr = &countingGetInstanceProcAddr;
  desc.getDeviceProcAddr = &countingGetDeviceProcAddr;
  return take(glint::Context::create(desc), "Context::create");
}

// A few GPU timestamps: each timed() submits one command buffer, waits, and returns the intervals
// between consecutive queries in milliseconds.
class GpuClock {
 public:
  static constexpr uint32_t kQueries = 4;
  explicit GpuClock(glint::HeadlessDevice& gpu) : gpu_(gpu) {
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = kQueries;
    check(vkCreateQueryPool(gpu.device(), &info, nullptr, &pool_), "vkCreateQueryPool");
  }
  ~GpuClock() { vkDestroyQueryPool(gpu_.device(), pool_, nullptr); }
  VkQueryPool pool() const { return pool_; }
  // Milliseconds between a timestamp before what `work` records and one after it.
  double around(const std::function<void(VkCommandBuffer)>& work) {
    return timed(2, [&](VkCommandBuffer cmd) {
      stamp(cmd, 0);
      work(cmd);
      stamp(cmd, 1);
    })[0];
  }
  // `record` writes queries 0..used-1 itself (WaveTimestamps, or around()'s two).
  std::vector<double> timed(uint32_t used, const std::function<void(VkCommandBuffer)>& record) {
    take(gpu_.submit([&](VkCommandBuffer cmd) {
      vkCmdResetQueryPool(cmd, pool_, 0, kQueries);
      record(cmd);
    }), "submit");
    uint64_t ticks[kQueries] = {};
    check(vkGetQueryPoolResults(gpu_.device(), pool_, 0, used, sizeof(ticks), ticks, sizeof(uint64_t),
                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT), "vkGetQueryPoolResults");
    std::vector<double> ms;
    for (uint32_t i = 1; i < used; ++i) ms.push_back(double(ticks[i] - ticks[i - 1]) * gpu_.timestampPeriodNs() * 1e-6);
    return ms;
  }

 private:
  void stamp(VkCommandBuffer cmd, uint32_t query) const {
    vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, query);
  }
  glint::HeadlessDevice& gpu_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
};

// The yardstick: a bare 5-point Verlet step, one step per dispatch (examples/bench/bench_bare_step.comp).
class BareStep {
 public:
  BareStep(glint::HeadlessDevice& gpu, uint32_t size) : device_(gpu.device()), objects_(gpu.physicalDevice(), gpu.device()), size_(size) {
    for (pond::GpuImage& image : images_)
      image = objects_.createImage(VK_FORMAT_R32_SFLOAT, {size, size}, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    VkDescriptorSetLayoutBinding bindings[2] = {};
    for (uint32_t i = 0; i < 2; ++i) {
      bindings[i].binding = i;
      bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
      bindings[i].descriptorCount = 1;
      bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    layoutInfo.bindingCount = 2;
    layoutInfo.pBindings = bindings;
    check(vkCreateDescriptorSetLayout(device_, &layoutInfo, nullptr, &setLayout_), "vkCreateDescriptorSetLayout");
    VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, 12};
    VkPipelineLayoutCreateInfo pipelineLayoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    pipelineLayoutInfo.setLayoutCount = 1;
    pipelineLayoutInfo.pSetLayouts = &setLayout_;
    pipelineLayoutInfo.pushConstantRangeCount = 1;
    pipelineLayoutInfo.pPushConstantRanges = &range;
    check(vkCreatePipelineLayout(device_, &pipelineLayoutInfo, nullptr, &layout_), "vkCreatePipelineLayout");
    VkShaderModule module = objects_.createShader(glint::spirv::bench_bare_step_comp);
    VkComputePipelineCreateInfo pipelineInfo{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pipelineInfo.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    pipelineInfo.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipelineInfo.stage.module = module;
    pipelineInfo.stage.pName = "main";
    pipelineInfo.layout = layout_;
    check(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &pipelineInfo, nullptr, &pipeline_), "vkCreateComputePipelines");
    vkDestroyShaderModule(device_, module, nullptr);
    VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 4};
    VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    poolInfo.maxSets = 2;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &poolSize;
    check(vkCreateDescriptorPool(device_, &poolInfo, nullptr, &pool_), "vkCreateDescriptorPool");
    VkDescriptorSetLayout layouts[2] = {setLayout_, setLayout_};
    VkDescriptorSetAllocateInfo allocate{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    allocate.descriptorPool = pool_;
    allocate.descriptorSetCount = 2;
    allocate.pSetLayouts = layouts;
    check(vkAllocateDescriptorSets(device_, &allocate, sets_), "vkAllocateDescriptorSets");
    for (uint32_t s = 0; s < 2; ++s) {  // set s reads image s as h and overwrites image 1 - s
      VkDescriptorImageInfo infos[2] = {{VK_NULL_HANDLE, images_[s].view, VK_IMAGE_LAYOUT_GENERAL},
                                        {VK_NULL_HANDLE, images_[1 - s].view, VK_IMAGE_LAYOUT_GENERAL}};
      VkWriteDescriptorSet writes[2] = {};
      for (uint32_t b = 0; b < 2; ++b) {
        writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[b].dstSet = sets_[s];
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
        writes[b].pImageInfo = &infos[b];
      }
      vkUpdateDescriptorSets(device_, 2, writes, 0, nullptr);
    }
    take(gpu.submit([&](VkCommandBuffer cmd) {
      VkClearColorValue value{};
      value.float32[0] = 0.01f;
      VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      for (pond::GpuImage& image : images_) {
        pond::imageBarrier(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        vkCmdClearColorImage(cmd, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &value, 1, &range);
        pond::imageBarrier(cmd, image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL,
                           VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                           VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
      }
    }), "bare step clear");
  }
  ~BareStep() {
    vkDestroyPipeline(device_, pipeline_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    vkDestroyDescriptorPool(device_, pool_, nullptr);
    vkDestroyDescriptorSetLayout(device_, setLayout_, nullptr);
    for (pond::GpuImage& image : images_) objects_.destroy(image);
  }
  // `steps` dispatches, a compute-to-compute barrier between each two.
  void record(VkCommandBuffer cmd, uint32_t steps) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
    struct { int32_t width, height; float courantSquared; } constants{int32_t(size_), int32_t(size_), 0.25f};
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
    for (uint32_t i = 0; i < steps; ++i) {
      if (i > 0) {
        VkMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        barrier.srcStageMask = barrier.dstStageMask = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
        barrier.srcAccessMask = barrier.dstAccessMask = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
        VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dependency.memoryBarrierCount = 1;
        dependency.pMemoryBarriers = &barrier;
        vkCmdPipelineBarrier2(cmd, &dependency);
      }
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &sets_[current_], 0, nullptr);
      vkCmdDispatch(cmd, (size_ + 15) / 16, (size_ + 15) / 16, 1);
      current_ = 1 - current_;
    }
  }

 private:
  VkDevice device_;
  pond::GpuObjects objects_;
  uint32_t size_;
  pond::GpuImage images_[2];
  VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet sets_[2] = {};
  uint32_t current_ = 0;
};

std::vector<float> wavePattern(uint32_t size) {
  std::vector<float> h(size_t(size) * size);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x)
      h[size_t(y) * size + x] = 0.01f * std::sin(0.21f * float(x)) * std::cos(0.17f * float(y));
  return h;
}

// Rocks: a few discs of obstacle cells, so that the obstacle variant of the step runs.
std::vector<uint8_t> rockMask(uint32_t size) {
  std::vector<uint8_t> mask(size_t(size) * size, 0);
  const float r = 0.06f * float(size);
  const float centres[3][2] = {{0.3f, 0.3f}, {0.7f, 0.4f}, {0.45f, 0.75f}};
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x)
      for (const auto& c : centres) {
        const float dx = float(x) - c[0] * float(size), dy = float(y) - c[1] * float(size);
        if (dx * dx + dy * dy < r * r) mask[size_t(y) * size + x] = 1;
      }
  return mask;
}

// A bumpy RGBA8 normal map (tangent space, +z up) whose mips have real variance.
std::vector<std::byte> bumpyNormals(uint32_t size) {
  std::vector<std::byte> texels(size_t(size) * size * 4);
  for (uint32_t y = 0; y < size; ++y)
    for (uint32_t x = 0; x < size; ++x) {
      const float sx = 0.5f * std::sin(0.05f * float(x) + 0.3f * std::sin(0.011f * float(y)));
      const float sy = 0.5f * std::cos(0.07f * float(y) + 0.2f * std::sin(0.013f * float(x)));
      const float len = std::sqrt(sx * sx + sy * sy + 1.0f);
      const float n[3] = {sx / len, sy / len, 1.0f / len};
      std::byte* t = &texels[(size_t(y) * size + x) * 4];
      for (int c = 0; c < 3; ++c) t[c] = std::byte(uint8_t(std::lround((n[c] * 0.5f + 0.5f) * 255.0f)));
      t[3] = std::byte{255};
    }
  return texels;
}

struct WaveRow {
  uint32_t size = 0;
  uint32_t gpuSteps = 0, cpuSteps = 0;
  double bareMsPerStep = 0, waveMsPerStep = 0, waveFullMsPerStep = 0, blockedMsPerStep = 0, cpuMsPerStep = 0;
  double ratio = 0, fullRatio = 0, blockedRatio = 0;  // medians of per-run ratios (same run)
  uint64_t waveBytes = 0;
  uint32_t stripRows = 0;  // the blocked column's, as WaveSim resolved them (0: not the strips)
  // The interval after the steps, ms a run (median), with one timestamp's cost: the publish pass, outside
  // the step columns' intervals, for full and for the blocked column (nothing when its last step
  // dispatch publishes, inside its interval).
  double fullPublishMs = 0, blockedPublishMs = 0;
  double cellsPerSecond(double msPerStep) const { return msPerStep > 0 ? double(size) * size / (msPerStep * 1e-3) : 0; }
};

struct ToksvigVariant {
  glint::MipPath path = glint::MipPath::singlePass;
  uint32_t blockSide = 0;
  double pipelineMs = 0, gpuMs = 0;
};

struct StartupFigures {
  double contextMs = 0, waveSimMs = 0, toksvigMs = 0, specularMs = 0, firstUseMs = 0, pipelineMs = 0;
  uint32_t threads = 1;
  double objectsMs = 0;  // wall clock from the first object's create() to the last one's return
  uint32_t pipelines = 0, wavePipelines = 0;
  double wavePipelineMs = 0;
  double totalMs() const { return contextMs + objectsMs; }
  uint64_t waveSimBytes = 0, toksvigBytes = 0, specularBytes = 0;
  uint32_t substepsUsed = 1;                 // the start-up WaveSim's, as WaveSim resolved them
  // The start-up WaveSim's kernel as WaveSim resolved it; the blocked column's default follows it.
  glint::WaveBlockedKernel blockedKernelUsed = glint::WaveBlockedKernel::registerStrips;
  const char* blockedKernelName() const {
    return blockedKernelUsed == glint::WaveBlockedKernel::sharedTiles ? "tiles" : "strips";
  }
};

// plain and full run one step per dispatch (substepsPerDispatch = 1); `blocked` is the full set-up
// with temporal blocking (substepsPerDispatch as given: --substeps, else the blocked kernel's most).
glint::WaveSimDesc benchWaveDesc(uint32_t size, bool full, uint32_t substeps = 1,
                                 glint::WaveBlockedKernel kernel = glint::WaveBlockedKernel::automatic,
                                 uint32_t stripRows = 0) {
  glint::WaveSimDesc desc;
  desc.substepsPerDispatch = substeps;
  desc.blockedKernel = kernel;
  desc.stripRows = stripRows;
  desc.width = desc.height = size;
  desc.courantSquared = 0.25f;
  desc.dampingPerSecond = 0.25f;
  desc.maxStepsPerFrame = 1024;
  if (full) {  // what the pond uses: sponge edges, obstacles (set by the caller)
    desc.edges = glint::WaveEdges::all(glint::WaveBoundary::sponge);
    desc.spongeWidth = std::min<uint32_t>(16, size / 4);
  }
  return desc;
}

glint::ToksvigMipGeneratorDesc benchToksvigDesc(uint32_t size) {
  glint::ToksvigMipGeneratorDesc desc;
  desc.width = desc.height = size;
  desc.decoding.encoding = glint::NormalEncoding::rgba8Unorm;
  return desc;
}

glint::SpecularLutDesc benchLutDesc() {
  glint::SpecularLutDesc desc;
  desc.exponents = {8.0f, 64.0f, 512.0f};
  desc.width = desc.height = 128;
  return desc;
}

}  // namespace

int main(int argc, char** argv) {
  glint::tools::BenchOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseBenchArguments(std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  const std::string jsonPath = options.jsonPath, device = options.device, only = options.only;
  const bool quick = options.quick, waveOnly = options.waveOnly;
  uint32_t runs = options.runs, frames = options.frames;
  const uint32_t substeps = options.substeps;
  using Kernel = glint::WaveBlockedKernel;
  const Kernel blockedKernel = options.blockedKernel == "strips"  ? Kernel::registerStrips
                               : options.blockedKernel == "tiles" ? Kernel::sharedTiles
                                                                  : Kernel::automatic;
  const bool timeWater = only == "all";
  if (runs == 0) runs = quick ? 3 : 7;
  if (frames == 0) frames = quick ? 8 : 60;
  const uint32_t stepDivisor = quick ? 8 : 1;

  try {
    // Mesa reads this when the device is created; lavapipe compiles a pipeline with LLVM at its first
    // dispatch and keeps the result in ~/.cache/mesa_shader_cache, which hides that cost after one run.
    if (options.coldShaderCache && setenv("MESA_SHADER_CACHE_DISABLE", "true", 1) != 0)
      throw std::runtime_error("cannot set MESA_SHADER_CACHE_DISABLE");
    const char* cacheEnv = std::getenv("MESA_SHADER_CACHE_DISABLE");
    const std::string shaderCacheDisable = cacheEnv ? cacheEnv : "unset";
    // glibc reads its tunables at process start; recorded because glibc.malloc.hugetlb=1 changes how much
    // lavapipe's pipeline creation pays for page faults (examples/bench/README.md, Start-up).
    const char* tunablesEnv = std::getenv("GLIBC_TUNABLES");
    const std::string glibcTunables = tunablesEnv ? tunablesEnv : "unset";
    glint::HeadlessDesc headlessDesc;
    headlessDesc.device = device;
    headlessDesc.validation = options.validation;
    glint::HeadlessDevice gpu = take(glint::HeadlessDevice::create(headlessDesc), "HeadlessDevice::create");
    // With --validate, any message of the layer fails the run, before the JSON is written.
    auto checkValidation = [&] {
      if (const uint32_t messages = gpu.validationMessageCount(); messages > 0)
        throw std::runtime_error(std::to_string(messages) + " validation message(s), the last: " +
                                 gpu.lastValidationMessage());
    };
    const char* threadsEnv = std::getenv("LP_NUM_THREADS");
    const std::string threads = threadsEnv ? threadsEnv : "unset";
    std::printf("glint-bench: %s, LP_NUM_THREADS=%s, MESA_SHADER_CACHE_DISABLE=%s, GLIBC_TUNABLES=%s, %u runs per figure after a "
                "warm-up%s%s\n",
                gpu.driverInfo().c_str(), threads.c_str(), shaderCacheDisable.c_str(), glibcTunables.c_str(), runs,
                quick ? " (--quick)" : "", options.validation ? " (--validate: the figures include the layer's cost)" : "");
    if (gpu.timestampPeriodNs() <= 0) throw std::runtime_error("the queue has no timestamps");

    // Start-up first, before anything has compiled a pipeline in this process: Context::create, then one
    // object of each type (each creates its pipelines). Then the first use of each (on lavapipe the
    // shader compilation finishes at the first dispatch).
    StartupFigures startup;
    glint::Context context = [&] {
      const Clock::time_point t = Clock::now();
      glint::Context c = createCountingContext(gpu);
      startup.contextMs = secondsSince(t) * 1e3;
      return c;
    }();
    {
      // Each object's create() is timed on the thread that runs it; with two threads, a second thread
      // creates the WaveSim while this one creates the Toksvig generator and the LUT baker. The longer job
      // runs here because a new thread's malloc arena starts empty and every page it grows faults: the
      // other way round, the objects took 49-54 ms instead of 43-47 (examples/bench/README.md, Start-up).
      startup.threads = waveOnly ? 1 : options.startupThreads;  // --wave-only makes one object
      std::optional<glint::WaveSim> simSlot;
      std::optional<glint::ToksvigMipGenerator> mips;
      std::optional<glint::SpecularLutBaker> lut;
      auto createWaveSim = [&] {
        const VkDeviceSize before = liveBytes;
        const uint32_t pipelinesBefore = threadPipelines;
        const int64_t nanosecondsBefore = threadPipelineNanoseconds;
        const Clock::time_point t = Clock::now();
        simSlot.emplace(
            take(glint::WaveSim::create(context, benchWaveDesc(128, false, substeps, blockedKernel)), "WaveSim::create"));
        startup.waveSimMs = secondsSince(t) * 1e3;
        startup.waveSimBytes = liveBytes - before;
        startup.wavePipelines = threadPipelines - pipelinesBefore;
        startup.wavePipelineMs = double(threadPipelineNanoseconds - nanosecondsBefore) * 1e-6;
      };
      auto createToksvigAndLut = [&] {
        VkDeviceSize before = liveBytes;
        Clock::time_point t = Clock::now();
        mips.emplace(take(glint::ToksvigMipGenerator::create(context, benchToksvigDesc(256)), "ToksvigMipGenerator::create"));
        startup.toksvigMs = secondsSince(t) * 1e3;
        startup.toksvigBytes = liveBytes - before;
        before = liveBytes;
        t = Clock::now();
        lut.emplace(take(glint::SpecularLutBaker::create(context, benchLutDesc()), "SpecularLutBaker::create"));
        startup.specularMs = secondsSince(t) * 1e3;
        startup.specularBytes = liveBytes - before;
      };
      const Clock::time_point objectsStart = Clock::now();
      if (startup.threads == 2) {
        std::exception_ptr failure;
        std::thread second([&] {
          try {
            createWaveSim();
          } catch (...) {
            failure = std::current_exception();
          }
        });
        try {
          createToksvigAndLut();
        } catch (...) {
          second.join();
          throw;
        }
        second.join();
        if (failure) std::rethrow_exception(failure);
      } else {
        createWaveSim();
        if (!waveOnly) createToksvigAndLut();
      }
      startup.objectsMs = secondsSince(objectsStart) * 1e3;
      glint::WaveSim& sim = *simSlot;
      startup.substepsUsed = sim.substepsPerDispatch();
      startup.blockedKernelUsed = sim.blockedKernel();
      startup.pipelines = pipelinesCreated;
      startup.pipelineMs = pipelineMs();
      const std::vector<std::byte> normals = bumpyNormals(256);
      const Clock::time_point t = Clock::now();
      take(gpu.submit([&](VkCommandBuffer cmd) {
        sim.recordSteps(cmd, 2);
        if (mips) {
          glint::ToksvigMipRecordDesc record;
          record.hostPixels = normals;
          take(mips->record(cmd, record), "ToksvigMipGenerator::record");
        }
        if (lut) lut->record(cmd);
      }), "first use");
      startup.firstUseMs = secondsSince(t) * 1e3;
    }
    if (startup.threads == 1)
      std::printf("start-up: Context %.2f ms + WaveSim 128^2 %.2f + ToksvigMipGenerator 256^2 %.2f + SpecularLutBaker %.2f = %.2f ms, "
                  "of which %u vkCreateComputePipelines %.2f ms (first use of all three: %.1f ms more)\n",
                  startup.contextMs, startup.waveSimMs, startup.toksvigMs, startup.specularMs, startup.totalMs(),
                  startup.pipelines, startup.pipelineMs, startup.firstUseMs);
    else
      std::printf("start-up on 2 threads: Context %.2f ms + %.2f ms for the objects (this thread: ToksvigMipGenerator 256^2 %.2f + "
                  "SpecularLutBaker %.2f; a second: WaveSim 128^2 %.2f) = %.2f ms; %u vkCreateComputePipelines took %.2f ms "
                  "summed over the threads (first use of all three: %.1f ms more)\n",
                  startup.contextMs, startup.objectsMs, startup.toksvigMs, startup.specularMs, startup.waveSimMs,
                  startup.totalMs(), startup.pipelines, startup.pipelineMs, startup.firstUseMs);
    std::printf("  WaveSim 128^2 (substepsPerDispatch = %u: %u in effect, blocked kernel %s: %s) made %u pipelines in %.2f ms%s\n",
                substeps, startup.substepsUsed, options.blockedKernel.c_str(), startup.blockedKernelName(),
                startup.wavePipelines, startup.wavePipelineMs, waveOnly ? " (--wave-only: no Toksvig or LUT objects)" : "");
    std::printf("memory held: WaveSim 128^2 %llu bytes, ToksvigMipGenerator 256^2 %llu, SpecularLutBaker 3 x 128^2 %llu\n",
                (unsigned long long)startup.waveSimBytes, (unsigned long long)startup.toksvigBytes,
                (unsigned long long)startup.specularBytes);

    // The blocked column shows temporal blocking: without --substeps, the most steps a dispatch of the
    // kernel WaveSim resolved for the start-up WaveSim (automatic: the strips on a CPU device, the tiles
    // where the strips would spill), 8 for the strips and 4 for the tiles. Automatic would be one step a
    // dispatch, the full column again.
    const uint32_t blockedSubsteps = substeps != 0 ? substeps
                                     : startup.blockedKernelUsed == Kernel::sharedTiles
                                         ? glint::kWaveTilesMaxSubstepsPerDispatch
                                         : glint::kWaveMaxSubstepsPerDispatch;

    // The JSON file's head and its last object, start-up: shared by a full run and --only startup.
    auto openJson = [&]() -> std::string {
      std::string file;
      appendf(file, "{\n  \"device\": %s,\n  \"driver\": %s,\n  \"lp_num_threads\": %s,\n  \"runs\": %u,\n  \"quick\": %s,\n",
              jsonString(gpu.deviceName()).c_str(), jsonString(gpu.driverInfo()).c_str(), jsonString(threads).c_str(),
              runs, quick ? "true" : "false");
      appendf(file, "  \"mesa_shader_cache_disable\": %s,\n  \"glibc_tunables\": %s,\n", jsonString(shaderCacheDisable).c_str(),
              jsonString(glibcTunables).c_str());
      appendf(file,
              "  \"substeps_per_dispatch\": %u,\n  \"blocked_kernel\": %s,\n  \"substeps_per_dispatch_used\": %u,\n"
              "  \"blocked_kernel_used\": %s,\n  \"blocked_substeps_per_dispatch\": %u,\n  \"strip_rows\": %u,\n",
              substeps, jsonString(options.blockedKernel).c_str(), startup.substepsUsed,
              jsonString(startup.blockedKernelName()).c_str(), blockedSubsteps, options.stripRows);
      return file;
    };
    auto closeJsonWithStartup = [&](std::string file) {
      appendf(file,
              "  \"startup\": {\"threads\": %u, \"context_ms\": %.6g, \"wavesim_ms\": %.6g, \"toksvig_mips_ms\": %.6g, "
              "\"specular_lut_ms\": %.6g, \"objects_ms\": %.6g, \"total_ms\": %.6g, \"pipelines\": %u, \"pipelines_ms\": %.6g, \"first_use_ms\": %.6g, "
              "\"wavesim_128_bytes\": %llu, \"toksvig_mips_256_bytes\": %llu, \"specular_lut_bytes\": %llu}\n}\n",
              startup.threads, startup.contextMs, startup.waveSimMs, startup.toksvigMs, startup.specularMs,
              startup.objectsMs, startup.totalMs(), startup.pipelines, startup.pipelineMs, startup.firstUseMs,
              (unsigned long long)startup.waveSimBytes,
              (unsigned long long)startup.toksvigBytes, (unsigned long long)startup.specularBytes);
      if (const std::string problem = glint::tools::writeTextFile(jsonPath, file); !problem.empty())
        throw std::runtime_error(problem);
      std::printf("wrote %s\n", jsonPath.c_str());
    };
    if (only == "startup") {
      checkValidation();
      if (!jsonPath.empty()) closeJsonWithStartup(openJson());
      return 0;
    }
    GpuClock clock(gpu);

    // WaveSim step throughput beside the bare step and the CPU reference. Per run, the three GPU
    // variants run back to back, and each run's ratio is taken before the median.
    std::vector<WaveRow> rows;
    for (uint32_t size : options.sizes) {
      if (!timeWater) break;
      WaveRow row;
      row.size = size;
      const double cells = double(size) * size;
      // About 2^25 cell steps a run, but at least 32 steps: where the last blocked dispatch of a run also
      // publishes the surface (a limit of 2, or the tiles; the other columns publish outside their
      // interval), 8 steps a run at 2048^2 would be a single dispatch carrying a whole publish. --quick takes an
      // eighth, but never fewer than one full blocked dispatch: a blocked dispatch costs the same for
      // any step count up to its limit, so 4 steps at 8 a dispatch showed blocking at half its rate.
      const uint32_t steps = std::clamp<uint32_t>(uint32_t((1u << 25) / cells), 32, 400);
      row.gpuSteps = std::max({2u, blockedSubsteps, steps / stepDivisor});
      row.cpuSteps = std::max<uint32_t>(1, row.gpuSteps / 8);
      std::printf("WaveSim %u x %u: %u steps per run ...\n", size, size, row.gpuSteps);
      std::fflush(stdout);
      const std::vector<float> pattern = wavePattern(size);
      const VkDeviceSize before = liveBytes;
      glint::WaveSim plain = take(glint::WaveSim::create(context, benchWaveDesc(size, false)), "WaveSim::create");
      row.waveBytes = liveBytes - before;
      glint::WaveSim full = take(glint::WaveSim::create(context, benchWaveDesc(size, true)), "WaveSim::create");
      glint::WaveSim blocked =
          take(glint::WaveSim::create(context, benchWaveDesc(size, true, blockedSubsteps, blockedKernel, options.stripRows)),
               "WaveSim::create");
      row.stripRows = blocked.stripRows();
      take(plain.setState(pattern), "setState");
      take(full.setState(pattern), "setState");
      take(blocked.setState(pattern), "setState");
      take(full.setObstacles(rockMask(size)), "setObstacles");
      take(blocked.setObstacles(rockMask(size)), "setObstacles");
      BareStep bare(gpu, size);
      // The steps' interval; the publish pass's after it into *publishMs (recordSteps' second interval).
      auto runWave = [&](glint::WaveSim& sim, uint32_t steps, std::vector<double>* publishMs = nullptr) {
        const glint::WaveTimestamps stamps{clock.pool(), 0};
        const std::vector<double> ms = clock.timed(3, [&](VkCommandBuffer cmd) { sim.recordSteps(cmd, steps, &stamps); });
        if (publishMs != nullptr) publishMs->push_back(ms[1]);
        return ms[0];
      };
      auto runBare = [&](uint32_t steps) {
        return clock.around([&](VkCommandBuffer cmd) { bare.record(cmd, steps); });
      };
      runWave(plain, row.gpuSteps);  // warm-up (and the uploads)
      runWave(full, row.gpuSteps);
      runWave(blocked, row.gpuSteps);
      runBare(row.gpuSteps);
      std::vector<double> bareMs, waveMs, fullMs, blockedMs, ratios, fullRatios, blockedRatios, fullPublish, blockedPublish;
      for (uint32_t r = 0; r < runs; ++r) {
        const double b = runBare(row.gpuSteps) / row.gpuSteps;
        const double w = runWave(plain, row.gpuSteps) / row.gpuSteps;
        const double f = runWave(full, row.gpuSteps, &fullPublish) / row.gpuSteps;
        const double k = runWave(blocked, row.gpuSteps, &blockedPublish) / row.gpuSteps;
        blockedMs.push_back(k);
        blockedRatios.push_back(b / k);
        bareMs.push_back(b);
        waveMs.push_back(w);
        fullMs.push_back(f);
        ratios.push_back(b / w);  // WaveSim cells/s over bare cells/s
        fullRatios.push_back(b / f);
      }
      row.bareMsPerStep = median(bareMs);
      row.waveMsPerStep = median(waveMs);
      row.waveFullMsPerStep = median(fullMs);
      row.ratio = median(ratios);
      row.fullRatio = median(fullRatios);
      row.blockedMsPerStep = median(blockedMs);
      row.blockedRatio = median(blockedRatios);
      row.fullPublishMs = median(fullPublish);
      row.blockedPublishMs = median(blockedPublish);

      glint::reference::WaveParameters parameters;
      parameters.width = parameters.height = size;
      parameters.courantSquared = plain.courantSquared();
      parameters.dampingPerStep = plain.dampingPerStep();
      glint::reference::WaveReference reference(parameters);
      reference.setState(pattern);
      reference.step(1);  // warm-up
      std::vector<double> cpuMs;
      for (uint32_t r = 0; r < runs; ++r) {
        const Clock::time_point t = Clock::now();
        reference.step(row.cpuSteps);
        cpuMs.push_back(secondsSince(t) * 1e3 / row.cpuSteps);
      }
      row.cpuMsPerStep = median(cpuMs);
      rows.push_back(row);
    }

    // The seed configuration inside a full 1280 x 720 pond frame: 128 x 128, two steps a frame at 120
    // steps per second and 60 frames per second, published, then the pond drawn.
    double frameSim = 0, framePublish = 0, frameDraw = 0;
    uint32_t timedFrames = 0;
    // What the pond's WaveSim runs (pond::PondSimulation::substepsFor: 0 asks for 2 on a CPU device).
    const uint32_t pondSubsteps = pond::PondSimulation::substepsFor(gpu.context(), substeps);
    if (timeWater) {
      std::printf("pond frame 1280 x 720, 128 x 128 seed grid: %u frames ...\n", frames);
      std::fflush(stdout);
      constexpr uint32_t kFramesInFlight = 2;
      pond::PondSimulationDesc simulationDesc;
      simulationDesc.framesInFlight = kFramesInFlight;
      simulationDesc.substepsPerDispatch = substeps;
      pond::PondSimulation simulation(gpu.context(), simulationDesc);
      pond::PondRendererDesc rendererDesc;
      rendererDesc.framesInFlight = kFramesInFlight;
      rendererDesc.surfaceView = simulation.surface().view;
      rendererDesc.surfaceSampler = simulation.surface().sampler;
      rendererDesc.waterGridSize = simulationDesc.gridSize;
      pond::PondRenderer renderer(gpu, rendererDesc);
      pond::FrameTimer timer(gpu, kFramesInFlight);
      pond::GpuObjects objects(gpu.physicalDevice(), gpu.device());
      pond::GpuImage color = objects.createImage(rendererDesc.colorFormat, rendererDesc.extent, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
      VkDevice vkDevice = gpu.device();
      std::vector<pond::FrameSlot> slots(kFramesInFlight);
      for (pond::FrameSlot& slot : slots) slot = pond::createFrameSlot(vkDevice, gpu.queueFamilyIndex());
      std::vector<double> simMs, publishMs, drawMs;
      const uint32_t warmup = 2;
      auto collect = [&](uint32_t index, uint32_t frame) {
        const pond::StageTimes times = timer.collect(index);
        if (times.valid && frame >= warmup) {
          simMs.push_back(times.simulation);
          publishMs.push_back(times.publish);
          drawMs.push_back(times.draw);
        }
      };
      const float frameSeconds = 1.0f / 60.0f;
      const pond::IdleOnExit idle(vkDevice);  // an exception below leaves frames in flight
      for (uint32_t frame = 0; frame < frames + warmup; ++frame) {
        const uint32_t index = frame % kFramesInFlight;
        pond::FrameSlot& slot = slots[index];
        pond::waitForSlot(vkDevice, slot);
        if (frame >= kFramesInFlight) collect(index, frame - kFramesInFlight);
        pond::beginFrame(vkDevice, slot);
        const float seconds = float(frame + 1) * frameSeconds;
        pond::recordFrame(slot.cmd, index, simulation, renderer, timer, frameSeconds, seconds, {},
                          pond::FrameTarget{color.image, color.view});
        pond::submitFrame(gpu.queue(), slot);
      }
      check(vkDeviceWaitIdle(vkDevice), "vkDeviceWaitIdle");
      for (uint32_t i = 0; i < kFramesInFlight; ++i) {
        const uint32_t frame = frames + warmup - kFramesInFlight + i;
        collect(frame % kFramesInFlight, frame);
      }
      frameSim = median(simMs);
      framePublish = median(publishMs);
      frameDraw = median(drawMs);
      timedFrames = uint32_t(simMs.size());
      for (pond::FrameSlot& slot : slots) pond::destroy(vkDevice, slot);
      objects.destroy(color);
    }
    const double frameWater = frameSim + framePublish;
    const double frameTotal = frameWater + frameDraw;
    const double frameShare = frameTotal > 0 ? frameWater / frameTotal : 0;

    // What a timestamp itself costs: the interval between two back-to-back timestamps. On lavapipe each
    // vkCmdWriteTimestamp2 flushes the device (about 70 us on the build machine), and every interval
    // carries one such cost. Against a step or chain figure it is noise; against a sub-millisecond frame
    // stage it is not, so the seed frame is also timed in batches below.
    std::vector<double> emptyMs;
    for (uint32_t r = 0; r < runs; ++r)
      emptyMs.push_back(clock.around([](VkCommandBuffer) {}));
    const double timestampOverheadMs = median(emptyMs);
    // An interval between two timestamps less the cost it carries of them (never below 0).
    auto withoutStamps = [&](double ms) { return std::max(0.0, ms - timestampOverheadMs); };

    // The seed configuration on its own: the pond's simulation (128 x 128, rain, the boat, obstacles, two
    // steps and the publish per 60 Hz frame) without the pond drawn, kSeedBatch frames recorded back to
    // back in one command buffer between two timestamps, less the empty interval, per frame. Its slots
    // ring over kSeedBatch frames, so each frame of a batch has its own and the previous batch has
    // finished (WaveSimDesc::framesInFlight).
    constexpr uint32_t kSeedBatch = 8;
    double seedMs = 0;
    if (timeWater) {
      pond::PondSimulationDesc seedDesc;
      seedDesc.framesInFlight = kSeedBatch;
      seedDesc.substepsPerDispatch = substeps;
      pond::PondSimulation seed(gpu.context(), seedDesc);
      const float frameSeconds = 1.0f / 60.0f;
      uint32_t frame = 0;
      auto batch = [&] {
        return clock.around([&](VkCommandBuffer cmd) {
          for (uint32_t i = 0; i < kSeedBatch; ++i, ++frame) seed.record(cmd, frameSeconds, float(frame + 1) * frameSeconds);
        });
      };
      batch();  // warm-up: the first record clears the state and bakes the cell factors
      std::vector<double> perFrame;
      for (uint32_t r = 0; r < runs; ++r) perFrame.push_back(withoutStamps(batch()) / kSeedBatch);
      seedMs = median(perFrame);
    }
    const double seedShare = frameTotal > 0 ? seedMs / frameTotal : 0;

    // ToksvigMipGenerator: the whole chain of a 2048 x 2048 RGBA8 map (host texels uploaded once, in the
    // warm-up; the timed records reuse them), beside the CPU reference.
    double toksvigGpuMs = 0, toksvigCpuMs = 0, toksvigCreateMs = 0, lutGpuMs = 0, lutCpuMs = 0;
    uint64_t toksvigBytes = 0;
    std::vector<ToksvigVariant> toksvigVariants;
    uint32_t toksvigLevels = 0;
    if (!waveOnly) {
      std::printf("Toksvig mip chain 2048 x 2048 and specular LUT ...\n");
      std::fflush(stdout);
      const std::vector<std::byte> normals = bumpyNormals(2048);
      const VkDeviceSize before = liveBytes;
      const Clock::time_point created = Clock::now();
      glint::ToksvigMipGenerator mips = take(glint::ToksvigMipGenerator::create(context, benchToksvigDesc(2048)), "ToksvigMipGenerator::create");
      toksvigCreateMs = secondsSince(created) * 1e3;
      toksvigBytes = liveBytes - before;
      toksvigLevels = mips.levelCount();
      // One timed chain of `generator`; the first run of each generator uploads the texels.
      auto runChain = [&](glint::ToksvigMipGenerator& generator, bool upload) {
        glint::ToksvigMipRecordDesc record;
        if (upload) record.hostPixels = normals;
        return clock.around([&](VkCommandBuffer cmd) { take(generator.record(cmd, record), "ToksvigMipGenerator::record"); });
      };
      runChain(mips, true);
      std::vector<double> gpuMs, cpuMs;
      for (uint32_t r = 0; r < runs; ++r) gpuMs.push_back(runChain(mips, false));
      toksvigGpuMs = median(gpuMs);
      glint::NormalDecoding decoding;
      const glint::NormalMapPixels pixels{2048, 2048, normals};
      const uint32_t cpuRuns = quick ? 1 : 3;
      for (uint32_t r = 0; r < cpuRuns + 1; ++r) {
        const Clock::time_point t = Clock::now();
        take(glint::reference::toksvigMipChain(pixels, decoding), "reference::toksvigMipChain");
        if (r > 0) cpuMs.push_back(secondsSince(t) * 1e3);
      }
      toksvigCpuMs = median(cpuMs);

      // The generator's variants side by side: pipeline compilation (start-up) against the chain's time.
      for (const ToksvigVariant& variant : {ToksvigVariant{glint::MipPath::singlePass, 4}, ToksvigVariant{glint::MipPath::singlePass, 8},
                                            ToksvigVariant{glint::MipPath::singlePass, 16}, ToksvigVariant{glint::MipPath::perLevel, 0}}) {
        ToksvigVariant row = variant;
        glint::ToksvigMipGeneratorDesc desc = benchToksvigDesc(2048);
        desc.path = row.path;
        desc.singlePassBlockSide = row.blockSide;
        const double compiledBefore = pipelineMs();
        glint::ToksvigMipGenerator generator = take(glint::ToksvigMipGenerator::create(context, desc), "ToksvigMipGenerator::create");
        row.pipelineMs = pipelineMs() - compiledBefore;
        runChain(generator, true);
        std::vector<double> variantMs;
        for (uint32_t r = 0; r < runs; ++r) variantMs.push_back(runChain(generator, false));
        row.gpuMs = median(variantMs);
        toksvigVariants.push_back(row);
      }

      glint::SpecularLutBaker lut = take(glint::SpecularLutBaker::create(context, benchLutDesc()), "SpecularLutBaker::create");
      auto runLut = [&] {
        return clock.around([&](VkCommandBuffer cmd) { lut.record(cmd); });
      };
      runLut();
      gpuMs.clear();
      cpuMs.clear();
      for (uint32_t r = 0; r < runs; ++r) gpuMs.push_back(runLut());
      lutGpuMs = median(gpuMs);
      for (uint32_t r = 0; r < runs + 1; ++r) {
        const Clock::time_point t = Clock::now();
        for (float s : benchLutDesc().exponents)
          if (glint::reference::bakeTable(glint::SpecularLutLayout::warped, 128, 128, s).empty()) throw std::runtime_error("empty table");
        if (r > 0) cpuMs.push_back(secondsSince(t) * 1e3);
      }
      lutCpuMs = median(cpuMs);
    }

    std::printf("\ntimestamp cost: %.3f ms between two back-to-back timestamps (each interval below carries one)\n",
                timestampOverheadMs);
    // The table, and the frame figures: only what this run timed (--only toksvig times neither).
    if (timeWater) {
      std::printf("\nWaveSim step, GPU timestamps, median of %u runs (plain: reflective edges + damping; full: sponge edges, "
                  "obstacles, damping; bare: examples/bench/bench_bare_step.comp; CPU: glint::reference::WaveReference):\n", runs);
      std::printf("  (plain and full: one step per dispatch; blocked: full with substepsPerDispatch = %u, blockedKernel %s)\n",
                  blockedSubsteps, options.blockedKernel.c_str());
      std::printf("%6s %6s | %9s %9s %9s %9s %9s | %8s %8s %8s | %9s %9s | %9s | %8s\n", "grid", "steps", "bare", "WaveSim",
                  "full", "blocked", "CPU", "Wave/bare", "full/bare", "blk/bare", "ms/step", "growth", "ns/cell", "B/cell");
      std::printf("%6s %6s | %9s %9s %9s %9s %9s | %8s %8s %8s | %9s %9s | %9s | %8s\n", "", "", "Mcell/s", "Mcell/s",
                  "Mcell/s", "Mcell/s", "Mcell/s", "", "", "", "WaveSim", ("vs " + std::to_string(rows[0].size) + "^2").c_str(),
                  "WaveSim", "WaveSim");
      for (const WaveRow& row : rows) {
        const double growth = row.waveMsPerStep / rows[0].waveMsPerStep;
        const double cellRatio = double(row.size) * row.size / (double(rows[0].size) * rows[0].size);
        std::printf("%6u %6u | %9.1f %9.1f %9.1f %9.1f %9.1f | %8.2f %8.2f %8.2f | %9.4f %4.0fx/%-4.0f | %9.2f | %8.2f\n",
                    row.size, row.gpuSteps, row.cellsPerSecond(row.bareMsPerStep) * 1e-6,
                    row.cellsPerSecond(row.waveMsPerStep) * 1e-6, row.cellsPerSecond(row.waveFullMsPerStep) * 1e-6,
                    row.cellsPerSecond(row.blockedMsPerStep) * 1e-6, row.cellsPerSecond(row.cpuMsPerStep) * 1e-6, row.ratio,
                    row.fullRatio, row.blockedRatio, row.waveMsPerStep, growth, cellRatio, row.waveMsPerStep * 1e6 / (double(row.size) * row.size),
                    double(row.waveBytes) / (double(row.size) * row.size));
      }
      std::printf("  (growth: time per step relative to %u^2 / cell count relative to %u^2)\n", rows[0].size, rows[0].size);
      std::string stripRows;
      for (const WaveRow& row : rows)
        if (row.stripRows != 0)
          stripRows += (stripRows.empty() ? "" : ", ") + std::to_string(row.size) + "^2: " + std::to_string(row.stripRows);
      if (!stripRows.empty())
        std::printf("  (the blocked column's strips, rows each, stripRows = %u: %s)\n", options.stripRows, stripRows.c_str());
      std::string publishes;
      for (const WaveRow& row : rows) {
        char pair[64];
        std::snprintf(pair, sizeof pair, "%u^2: %.3f / %.3f", row.size, withoutStamps(row.fullPublishMs),
                      withoutStamps(row.blockedPublishMs));
        publishes += (publishes.empty() ? "" : ", ") + std::string(pair);
      }
      std::printf("  (the publish pass after a run's steps, outside the step columns, full / blocked ms, timestamp cost "
                  "removed; 0 when the last step dispatch publishes, inside the blocked column: %s)\n",
                  publishes.c_str());
      std::printf("1280 x 720 pond frame, 128 x 128 seed grid, median of %u frames: simulation %.3f ms + publish %.3f ms "
                  "= %.3f ms of %.2f ms (%.2f%%), each stage with one timestamp's cost (the pond asks for "
                  "substepsPerDispatch = %u)\n",
                  timedFrames, frameSim, framePublish, frameWater, frameTotal, 100.0 * frameShare, pondSubsteps);
      std::printf("seed configuration (the pond's simulation alone, %u frames a batch, timestamp cost removed): %.3f ms a frame, "
                  "%.2f%% of the pond frame  [target <= 0.5 ms, < 5%%]\n",
                  kSeedBatch, seedMs, 100.0 * seedShare);
    }
    if (!waveOnly) {
      std::printf("ToksvigMipGenerator 2048 x 2048 RGBA8, %u levels: GPU %.2f ms, CPU reference %.1f ms  [target <= 20 ms]; "
                  "create %.1f ms, holds %llu bytes\n",
                  toksvigLevels, toksvigGpuMs, toksvigCpuMs, toksvigCreateMs, (unsigned long long)toksvigBytes);
      for (const ToksvigVariant& v : toksvigVariants)
        std::printf("  %-10s (block side %2u): chain %.2f ms, pipeline compilation %.1f ms\n",
                    v.path == glint::MipPath::singlePass ? "singlePass" : "perLevel", v.blockSide, v.gpuMs, v.pipelineMs);
      std::printf("SpecularLutBaker 3 exponents x 128 x 128: GPU %.3f ms, CPU reference %.2f ms  [target <= 5 ms]\n", lutGpuMs, lutCpuMs);
    }
    std::printf("start-up (Context + one of each object): %.2f ms  [target <= 50 ms]\n", startup.totalMs());

    checkValidation();
    if (!jsonPath.empty()) {
      std::string file = openJson();
      appendf(file, "  \"timestamp_overhead_ms\": %.6g,\n", timestampOverheadMs);
      if (timeWater) {
        appendf(file, "  \"wave_step\": [\n");
        for (size_t i = 0; i < rows.size(); ++i) {
          const WaveRow& row = rows[i];
          appendf(file,
                  "    {\"size\": %u, \"steps\": %u, \"bare_cells_per_s\": %.6g, \"wavesim_cells_per_s\": %.6g, "
                  "\"wavesim_full_cells_per_s\": %.6g, \"cpu_reference_cells_per_s\": %.6g, \"wavesim_over_bare\": %.4f, "
                  "\"wavesim_full_over_bare\": %.4f, \"wavesim_blocked_cells_per_s\": %.6g, \"wavesim_blocked_over_bare\": %.4f, "
                  "\"blocked_strip_rows\": %u, \"full_publish_ms\": %.6g, \"blocked_publish_ms\": %.6g, "
                  "\"wavesim_ms_per_step\": %.6g, \"wavesim_bytes\": %llu, "
                  "\"wavesim_bytes_per_cell\": %.4f}%s\n",
                  row.size, row.gpuSteps, row.cellsPerSecond(row.bareMsPerStep), row.cellsPerSecond(row.waveMsPerStep),
                  row.cellsPerSecond(row.waveFullMsPerStep), row.cellsPerSecond(row.cpuMsPerStep), row.ratio, row.fullRatio,
                  row.cellsPerSecond(row.blockedMsPerStep), row.blockedRatio, row.stripRows,
                  withoutStamps(row.fullPublishMs), withoutStamps(row.blockedPublishMs),
                  row.waveMsPerStep, (unsigned long long)row.waveBytes,
                  double(row.waveBytes) / (double(row.size) * row.size), i + 1 < rows.size() ? "," : "");
        }
        appendf(file, "  ],\n");
        appendf(file,
                "  \"frame\": {\"grid\": 128, \"width\": 1280, \"height\": 720, \"frames\": %u, \"simulation_ms\": %.6g, "
                "\"publish_ms\": %.6g, \"water_ms\": %.6g, \"draw_ms\": %.6g, \"total_ms\": %.6g, \"water_share\": %.6g, "
                "\"seed_batch\": %u, \"seed_ms_per_frame\": %.6g, \"seed_share\": %.6g, "
                "\"pond_substeps_per_dispatch\": %u},\n",
                timedFrames, frameSim, framePublish, frameWater, frameDraw, frameTotal, frameShare, kSeedBatch, seedMs,
                seedShare, pondSubsteps);
      }
      if (!waveOnly) {
        appendf(file,
                "  \"toksvig_mips\": {\"size\": 2048, \"levels\": %u, \"gpu_ms\": %.6g, \"cpu_reference_ms\": %.6g, "
                "\"create_ms\": %.6g, \"bytes\": %llu},\n",
                toksvigLevels, toksvigGpuMs, toksvigCpuMs, toksvigCreateMs, (unsigned long long)toksvigBytes);
        appendf(file, "  \"toksvig_variants\": [\n");
        for (size_t i = 0; i < toksvigVariants.size(); ++i) {
          const ToksvigVariant& v = toksvigVariants[i];
          appendf(file, "    {\"path\": %s, \"block_side\": %u, \"gpu_ms\": %.6g, \"pipeline_ms\": %.6g}%s\n",
                  v.path == glint::MipPath::singlePass ? "\"singlePass\"" : "\"perLevel\"", v.blockSide, v.gpuMs,
                  v.pipelineMs, i + 1 < toksvigVariants.size() ? "," : "");
        }
        appendf(file, "  ],\n");
        appendf(file, "  \"specular_lut\": {\"exponents\": 3, \"size\": 128, \"gpu_ms\": %.6g, \"cpu_reference_ms\": %.6g},\n",
                lutGpuMs, lutCpuMs);
      }
      closeJsonWithStartup(std::move(file));
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "glint-bench: %s\n", error.what());
    return 1;
  }
}
