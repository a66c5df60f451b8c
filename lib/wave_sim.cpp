#include <glint/reference/wave.h>
#include <glint/wave_sim.h>
#include <glint_shaders/wave_disturb_blend_r16f_comp.spv.h>
#include <glint_shaders/wave_disturb_blend_rgba16f_comp.spv.h>
#include <glint_shaders/wave_disturb_comp.spv.h>
#include <glint_shaders/wave_publish_comp.spv.h>
#include <glint_shaders/wave_step_blocked_comp.spv.h>
#include <glint_shaders/wave_step_blocked_eight_levels_comp.spv.h>
#include <glint_shaders/wave_step_blocked_eight_levels_no_absorbing_comp.spv.h>
#include <glint_shaders/wave_step_blocked_no_absorbing_comp.spv.h>
#include <glint_shaders/wave_step_blocked_two_levels_comp.spv.h>
#include <glint_shaders/wave_step_blocked_two_levels_no_absorbing_comp.spv.h>
#include <glint_shaders/wave_step_comp.spv.h>
#include <glint_shaders/wave_step_no_absorbing_comp.spv.h>
#include <glint_shaders/wave_step_tiled_comp.spv.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "context_state.h"
#include "pipelines.h"
#include "resources.h"
#include "shader_interface.h"
#include "sync.h"

namespace glint {

static_assert(kWaveMaxSubstepsPerDispatch == gpu::kWaveMaxSubsteps &&
                  kWaveTilesMaxSubstepsPerDispatch == gpu::kWaveTileMaxSubsteps,
              "glint/wave_sim.h's limits are the shaders' (shader_interface.h)");

static_assert(sizeof(gpu::WaveStepConstants) == 32);
static_assert(sizeof(gpu::WaveDisturbConstants) == 44);
static_assert(sizeof(gpu::WaveFootprintData) == 32);
static_assert(uint32_t(WaveBoundary::reflective) == gpu::kWaveBoundaryReflective &&
              uint32_t(WaveBoundary::fixed) == gpu::kWaveBoundaryFixed &&
              uint32_t(WaveBoundary::periodic) == gpu::kWaveBoundaryPeriodic &&
              uint32_t(WaveBoundary::absorbing) == gpu::kWaveBoundaryAbsorbing &&
              uint32_t(WaveBoundary::sponge) == gpu::kWaveBoundarySponge);

namespace {

// The specialization constants every wave pass is built with (ids from shader_interface.h; a pass
// ignores the ones it does not declare).
struct WaveSpecialization {
  uint32_t groupX = gpu::kWaveGroupSize;
  uint32_t groupY = gpu::kWaveGroupSize;
  int32_t width = 0;
  int32_t height = 0;
  uint32_t edgeXMin = 0, edgeXMax = 0, edgeYMin = 0, edgeYMax = 0;
  int32_t spongeWidth = 1;
  VkBool32 cellFactors = VK_FALSE;
  int32_t blockLevels = int32_t(gpu::kWaveMaxSubsteps);
  int32_t blockRows = int32_t(gpu::kWaveBlockRows);
};
constexpr VkSpecializationMapEntry kSpecializationEntries[] = {
    {gpu::kWaveSpecGroupX, offsetof(WaveSpecialization, groupX), 4},
    {gpu::kWaveSpecGroupY, offsetof(WaveSpecialization, groupY), 4},
    {gpu::kWaveSpecWidth, offsetof(WaveSpecialization, width), 4},
    {gpu::kWaveSpecHeight, offsetof(WaveSpecialization, height), 4},
    {gpu::kWaveSpecEdgeXMin, offsetof(WaveSpecialization, edgeXMin), 4},
    {gpu::kWaveSpecEdgeXMax, offsetof(WaveSpecialization, edgeXMax), 4},
    {gpu::kWaveSpecEdgeYMin, offsetof(WaveSpecialization, edgeYMin), 4},
    {gpu::kWaveSpecEdgeYMax, offsetof(WaveSpecialization, edgeYMax), 4},
    {gpu::kWaveSpecSpongeWidth, offsetof(WaveSpecialization, spongeWidth), 4},
    {gpu::kWaveSpecCellFactors, offsetof(WaveSpecialization, cellFactors), 4},
    {gpu::kWaveSpecBlockLevels, offsetof(WaveSpecialization, blockLevels), 4},
    {gpu::kWaveSpecBlockRows, offsetof(WaveSpecialization, blockRows), 4},
};

// Where the wave passes keep the height and mask images between passes and between frames.
constexpr ImageState kComputeStorage{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                     VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
constexpr ImageState kClearTarget{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_CLEAR_BIT,
                                  VK_ACCESS_2_TRANSFER_WRITE_BIT};
constexpr ImageState kCopyTarget{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                                 VK_ACCESS_2_TRANSFER_WRITE_BIT};
// A height or mask image between passes, as a source state: anything earlier (passes, uploads, copies
// the engine or a tool made) that wrote it or read it.
constexpr ImageState kAfterPasses{VK_IMAGE_LAYOUT_GENERAL,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT};
constexpr ImageState kBlendHandOut{VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                   VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                   VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

Status invalid(const std::string& message) { return Status::error(ErrorCode::invalidArgument, message); }

bool isFiniteNumber(float value) { return std::isfinite(value); }

// What create derives from a valid description.
struct Derived {
  float courantSquared = 0;
  float dampingPerStep = 1;
  double stepRate = 60;
  uint32_t substeps = 1;  // at most this many steps per dispatch; 1: the one-step path
  WaveBlockedKernel blockedKernel = WaveBlockedKernel::registerStrips;  // resolved: never automatic
  // The register strips (substeps > 1 and blockedKernel registerStrips; both 0 otherwise): strips in a
  // workgroup's row, and rows a strip walks (WaveSimDesc::stripRows resolved).
  uint32_t stripGroup = 0;
  uint32_t stripRows = 0;
  // The blocked step lands the footprints in its first dispatch and publishes the surface in its last,
  // so that a frame of few steps is one dispatch: the tiles, and the strips' builds of up to
  // kWaveStripsFrameLevels levels. Otherwise the disturbance and publish passes do it, as without blocking.
  bool blockedFrame = false;
};

// WaveSimDesc::stripRows = 0 on a device whose strips run `group` to a workgroup: the tallest strips
// that still give each of lavapipe's threads two workgroups. A strip walks 2 * (levels + 1) rows more
// than its own (its halo above and below), so taller strips compute fewer cells twice: from 64 to 256
// rows that is 28% more rows walked than stored at 8 levels to 7%, and glint-bench's blocked column
// ran 0-29% faster from 256^2 up, 17% in the median (examples/bench/README.md, 2026-12-21). Fewer workgroups than
// threads would leave a thread idle. lavapipe runs LP_NUM_THREADS threads, by default one per CPU
// thread, which is what this counts. On other devices (unmeasured) the shortest.
uint32_t automaticStripRows(const WaveSimDesc& desc, uint32_t group, bool cpuDevice) {
  if (!cpuDevice) return gpu::kWaveBlockRows;
  const uint64_t threads = std::max(1u, std::thread::hardware_concurrency());
  const uint64_t groupsX = detail::divideRoundingUp(desc.width, group * gpu::kWaveBlockStrip);
  for (uint32_t rows : {4 * gpu::kWaveBlockRows, 2 * gpu::kWaveBlockRows})
    if (groupsX * detail::divideRoundingUp(desc.height, rows) >= 2 * threads) return rows;
  return gpu::kWaveBlockRows;
}

// The register strips' build that covers a limit of `substeps` steps a dispatch: the one with the fewest
// levels of 2, 4 and 8 (GLINT_WAVE_BLOCK_LEVELS). Its level count is what decides whether it lands the
// footprints and publishes (kWaveStripsFrameLevels; the shader's kFrame), so both sides ask this.
uint32_t stripBuildLevels(uint32_t substeps) { return substeps <= 2 ? 2 : substeps <= 4 ? 4 : gpu::kWaveMaxSubsteps; }

Status checkEdges(const WaveSimDesc& desc) {
  const WaveEdges& e = desc.edges;
  const struct {
    const char* name;
    WaveBoundary mode;
  } edges[] = {{"xMin", e.xMin}, {"xMax", e.xMax}, {"yMin", e.yMin}, {"yMax", e.yMax}};
  for (const auto& edge : edges)
    if (uint32_t(edge.mode) > uint32_t(WaveBoundary::sponge))
      return invalid(std::string("WaveSimDesc.edges.") + edge.name + " = " + std::to_string(uint32_t(edge.mode)) +
                     ": not a WaveBoundary");
  if ((e.xMin == WaveBoundary::periodic) != (e.xMax == WaveBoundary::periodic))
    return invalid(std::string("WaveSimDesc.edges: xMin = ") + toString(e.xMin) + " and xMax = " + toString(e.xMax) +
                   ": periodic must be set on both edges of an axis");
  if ((e.yMin == WaveBoundary::periodic) != (e.yMax == WaveBoundary::periodic))
    return invalid(std::string("WaveSimDesc.edges: yMin = ") + toString(e.yMin) + " and yMax = " + toString(e.yMax) +
                   ": periodic must be set on both edges of an axis");
  const bool absorbingX = e.xMin == WaveBoundary::absorbing || e.xMax == WaveBoundary::absorbing;
  const bool absorbingY = e.yMin == WaveBoundary::absorbing || e.yMax == WaveBoundary::absorbing;
  if (absorbingX && desc.width < 3)
    return invalid("WaveSimDesc.width = " + std::to_string(desc.width) +
                   ": an absorbing edge needs at least 3 cells across its axis");
  if (absorbingY && desc.height < 3)
    return invalid("WaveSimDesc.height = " + std::to_string(desc.height) +
                   ": an absorbing edge needs at least 3 cells across its axis");
  const uint32_t spongesX = (e.xMin == WaveBoundary::sponge ? 1u : 0u) + (e.xMax == WaveBoundary::sponge ? 1u : 0u);
  const uint32_t spongesY = (e.yMin == WaveBoundary::sponge ? 1u : 0u) + (e.yMax == WaveBoundary::sponge ? 1u : 0u);
  if (spongesX + spongesY > 0) {
    if (desc.spongeWidth == 0) return invalid("WaveSimDesc.spongeWidth = 0: must be at least 1");
    if (uint64_t(desc.spongeWidth) * spongesX > desc.width)
      return invalid("WaveSimDesc.spongeWidth = " + std::to_string(desc.spongeWidth) + ": " + std::to_string(spongesX) +
                     " sponge band(s) do not fit in width " + std::to_string(desc.width));
    if (uint64_t(desc.spongeWidth) * spongesY > desc.height)
      return invalid("WaveSimDesc.spongeWidth = " + std::to_string(desc.spongeWidth) + ": " + std::to_string(spongesY) +
                     " sponge band(s) do not fit in height " + std::to_string(desc.height));
    if (!(desc.spongeStrength > 0.0f && desc.spongeStrength <= 1.0f))
      return invalid("WaveSimDesc.spongeStrength = " + number(desc.spongeStrength) + ": must be in (0, 1]");
  }
  return {};
}

// Footprints a frame may land: each drop's, and two a body (its old pose lifted, its new one pressed
// in), each with its copies across periodic seams (reference::periodicCopies).
uint32_t footprintCapacity(const WaveSimDesc& desc) {
  return (desc.maxDropsPerFrame + 2 * desc.maxBodies) * reference::maxPeriodicCopies(desc.edges);
}

// The footprint ring: a frame's capacity in each of the framesInFlight slots (at least one footprint).
uint64_t footprintRingBytes(const WaveSimDesc& desc) {
  return uint64_t(std::max(footprintCapacity(desc), 1u)) * sizeof(gpu::WaveFootprintData) * desc.framesInFlight;
}

Result<Derived> checkDesc(const detail::ContextState& context, const WaveSimDesc& desc) {
  const uint32_t maxSize = context.properties.limits.maxImageDimension2D;
  if (desc.width < 2 || desc.width > maxSize)
    return invalid("WaveSimDesc.width = " + std::to_string(desc.width) + ": must be from 2 to " +
                   std::to_string(maxSize) + " (the device's maxImageDimension2D)");
  if (desc.height < 2 || desc.height > maxSize)
    return invalid("WaveSimDesc.height = " + std::to_string(desc.height) + ": must be from 2 to " +
                   std::to_string(maxSize) + " (the device's maxImageDimension2D)");
  if (!(isFiniteNumber(desc.stepRate) && desc.stepRate > 0.0f))
    return invalid("WaveSimDesc.stepRate = " + number(desc.stepRate) + ": must be a positive number of steps per second");
  if (!(isFiniteNumber(desc.dampingPerSecond) && desc.dampingPerSecond >= 0.0f))
    return invalid("WaveSimDesc.dampingPerSecond = " + number(desc.dampingPerSecond) + ": must be finite and >= 0");
  if (desc.maxStepsPerFrame < 1 || desc.maxStepsPerFrame > 1024)
    return invalid("WaveSimDesc.maxStepsPerFrame = " + std::to_string(desc.maxStepsPerFrame) + ": must be from 1 to 1024");
  if (desc.framesInFlight < 1 || desc.framesInFlight > 8)
    return invalid("WaveSimDesc.framesInFlight = " + std::to_string(desc.framesInFlight) + ": must be from 1 to 8");
  if (desc.maxDropsPerFrame > 65536)
    return invalid("WaveSimDesc.maxDropsPerFrame = " + std::to_string(desc.maxDropsPerFrame) + ": at most 65536");
  if (desc.maxBodies > 256) return invalid("WaveSimDesc.maxBodies = " + std::to_string(desc.maxBodies) + ": at most 256");
  if (desc.blendFormat != VK_FORMAT_UNDEFINED && desc.blendFormat != VK_FORMAT_R16_SFLOAT &&
      desc.blendFormat != VK_FORMAT_R16G16B16A16_SFLOAT)
    return invalid("WaveSimDesc.blendFormat = " + std::to_string(desc.blendFormat) +
                   ": must be VK_FORMAT_UNDEFINED (none), VK_FORMAT_R16_SFLOAT or VK_FORMAT_R16G16B16A16_SFLOAT");
  if (std::string problem =
          detail::readerStateProblem(context, desc.publishedState, "WaveSimDesc.publishedState", "the surface", false);
      !problem.empty())
    return invalid(problem);
  // glint waits for the engine's draws into the blend target (COLOR_ATTACHMENT_OUTPUT) on its queue.
  if (desc.blendFormat != VK_FORMAT_UNDEFINED && (context.queueFlags & VK_QUEUE_GRAPHICS_BIT) == 0)
    return invalid("WaveSimDesc.blendFormat = " + std::to_string(desc.blendFormat) +
                   ": the blend target is drawn into, and queue family " + std::to_string(context.queueFamilyIndex) +
                   ", glint's (ContextDesc.queueFamilyIndex), has no graphics");
  if (desc.substepsPerDispatch > gpu::kWaveMaxSubsteps)
    return invalid("WaveSimDesc.substepsPerDispatch = " + std::to_string(desc.substepsPerDispatch) +
                   ": must be from 0 (automatic) to " + std::to_string(gpu::kWaveMaxSubsteps));
  if (desc.blockedKernel > WaveBlockedKernel::sharedTiles)
    return invalid("WaveSimDesc.blockedKernel = " + std::to_string(uint32_t(desc.blockedKernel)) +
                   ": must be automatic (0), registerStrips (1) or sharedTiles (2)");
  if (desc.stripRows != 0 && desc.stripRows != gpu::kWaveBlockRows && desc.stripRows != 2 * gpu::kWaveBlockRows &&
      desc.stripRows != 4 * gpu::kWaveBlockRows)
    return invalid("WaveSimDesc.stripRows = " + std::to_string(desc.stripRows) + ": must be 0 (automatic), " +
                   std::to_string(gpu::kWaveBlockRows) + ", " + std::to_string(2 * gpu::kWaveBlockRows) + " or " +
                   std::to_string(4 * gpu::kWaveBlockRows));
  if (desc.blockedKernel == WaveBlockedKernel::sharedTiles && desc.substepsPerDispatch > gpu::kWaveTileMaxSubsteps)
    return invalid("WaveSimDesc.substepsPerDispatch = " + std::to_string(desc.substepsPerDispatch) +
                   " with blockedKernel = sharedTiles: the tiles advance at most " +
                   std::to_string(gpu::kWaveTileMaxSubsteps) + " steps a dispatch (registerStrips up to " +
                   std::to_string(gpu::kWaveMaxSubsteps) + ")");
  if (Status status = checkEdges(desc); !status) return status;

  Derived derived;
  derived.substeps = desc.substepsPerDispatch;
  const uint32_t sharedLimit = context.properties.limits.maxComputeSharedMemorySize;
  const bool tilesFit = sharedLimit >= gpu::kWaveBlockTileSharedBytes;
  if (desc.substepsPerDispatch > 1 && desc.blockedKernel == WaveBlockedKernel::sharedTiles && !tilesFit)
    return Status::error(ErrorCode::missingFeature,
                         "WaveSimDesc.blockedKernel = sharedTiles: the kernel needs " +
                             std::to_string(gpu::kWaveBlockTileSharedBytes) +
                             " bytes of compute shared memory and this device has " + std::to_string(sharedLimit) +
                             " (use registerStrips or automatic)");
  derived.blockedKernel = desc.blockedKernel;
  // The tiles for a GPU that has their shared memory, up to their step limit; the strips otherwise.
  const bool tilesTake = desc.substepsPerDispatch <= gpu::kWaveTileMaxSubsteps;
  if (derived.blockedKernel == WaveBlockedKernel::automatic)
    derived.blockedKernel = context.properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU && tilesFit && tilesTake
                                ? WaveBlockedKernel::sharedTiles
                                : WaveBlockedKernel::registerStrips;
  // Automatic is one step per dispatch for now: on lavapipe the register strips are slower than it at 2
  // steps a dispatch and faster at 4 and 8 from 512^2 up (most at 8), but a WaveSim with them takes
  // 35-45 ms to create at 2 and 4 and about 110 ms at 8 (11-13 ms without), which an engine should
  // choose to pay; the tiles run slowly there (see WaveSimDesc::substepsPerDispatch); no GPU has been
  // measured.
  if (derived.substeps == 0) derived.substeps = 1;
  if (derived.substeps > 1 && derived.blockedKernel == WaveBlockedKernel::registerStrips) {
    // A workgroup is one row of strips: one lavapipe subgroup (8 lanes) on a CPU device, where more
    // strips per workgroup would only leave small grids with fewer workgroups than threads; two
    // 32-wide waves elsewhere (unmeasured).
    const bool cpuDevice = context.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
    derived.stripGroup = cpuDevice ? 8 : 64;
    derived.stripRows = desc.stripRows != 0 ? desc.stripRows : automaticStripRows(desc, derived.stripGroup, cpuDevice);
  }
  derived.blockedFrame = derived.substeps > 1 && (derived.blockedKernel == WaveBlockedKernel::sharedTiles ||
                                                  stripBuildLevels(derived.substeps) <= gpu::kWaveStripsFrameLevels);
  // Storage images a pipeline binds: the blocked step 6, the disturbance pass 4 (5 with a blend image),
  // the one-step pass and the publish 3. Vulkan guarantees 4 per stage.
  const uint32_t storageImages = derived.substeps > 1 ? 6 : desc.blendFormat != VK_FORMAT_UNDEFINED ? 5 : 4;
  const uint32_t storageImageLimit = context.properties.limits.maxPerStageDescriptorStorageImages;
  if (storageImages > storageImageLimit)
    return Status::error(ErrorCode::missingFeature,
                         "WaveSimDesc: " + std::string(derived.substeps > 1 ? "substepsPerDispatch > 1" : "blendFormat") +
                             " needs " + std::to_string(storageImages) +
                             " storage images per stage, the device allows " + std::to_string(storageImageLimit));
  // The footprint ring is bound whole as one storage buffer.
  const uint64_t footprintBytes = footprintRingBytes(desc);
  const uint32_t bufferRange = context.properties.limits.maxStorageBufferRange;
  if (footprintBytes > bufferRange)
    return invalid("WaveSimDesc: maxDropsPerFrame = " + std::to_string(desc.maxDropsPerFrame) +
                   ", maxBodies = " + std::to_string(desc.maxBodies) + " and framesInFlight = " +
                   std::to_string(desc.framesInFlight) + " (with " +
                   std::to_string(reference::maxPeriodicCopies(desc.edges)) +
                   " copies of each footprint across periodic edges) need a footprint ring of " +
                   std::to_string(footprintBytes) + " bytes; the device's maxStorageBufferRange is " +
                   std::to_string(bufferRange));
  derived.stepRate = desc.stepRate;
  if (desc.courantSquared != 0.0f) {
    if (!(isFiniteNumber(desc.courantSquared) && desc.courantSquared > 0.0f))
      return invalid("WaveSimDesc.courantSquared = " + number(desc.courantSquared) +
                     ": must be > 0 (or 0 to derive k from waveSpeed, cellSize and stepRate)");
    if (desc.courantSquared > kMaxCourantSquared)
      return invalid("WaveSimDesc.courantSquared = " + number(desc.courantSquared) +
                     ": k = (c dt / dx)^2 above the stability bound; the largest allowed value is " +
                     number(kMaxCourantSquared));
    derived.courantSquared = desc.courantSquared;
  } else {
    if (!(isFiniteNumber(desc.cellSize) && desc.cellSize > 0.0f))
      return invalid("WaveSimDesc.cellSize = " + number(desc.cellSize) + ": must be a positive number of metres");
    if (!(isFiniteNumber(desc.waveSpeed) && desc.waveSpeed >= 0.0f))
      return invalid("WaveSimDesc.waveSpeed = " + number(desc.waveSpeed) + ": must be finite and >= 0");
    double k = courantSquared(desc.waveSpeed, 1.0 / derived.stepRate, desc.cellSize);
    if (k > kMaxCourantSquared) {
      if (!desc.raiseStepRateForStability) {
        const double largestSpeed = std::sqrt(double(kMaxCourantSquared)) * desc.cellSize * desc.stepRate;
        const double smallestRate = desc.waveSpeed / (std::sqrt(double(kMaxCourantSquared)) * desc.cellSize);
        return invalid("WaveSimDesc: k = (waveSpeed / (stepRate * cellSize))^2 = (" + number(desc.waveSpeed) + " / (" +
                       number(desc.stepRate) + " * " + number(desc.cellSize) + "))^2 = " + number(k) +
                       " is above the stability bound " + number(kMaxCourantSquared) +
                       " (the largest allowed k); at this stepRate and cellSize the largest allowed waveSpeed is " +
                       number(largestSpeed) + " m/s, or raise stepRate to at least " + number(smallestRate) +
                       " Hz (or set raiseStepRateForStability)");
      }
      const double multiplier = std::ceil(std::sqrt(k / double(kSafeCourantSquared)));
      derived.stepRate = desc.stepRate * multiplier;
      k = courantSquared(desc.waveSpeed, 1.0 / derived.stepRate, desc.cellSize);
      context.message(MessageSeverity::info, "WaveSim: stepRate raised from " + number(desc.stepRate) + " to " +
                                                 number(derived.stepRate) + " Hz so that k = " + number(k) +
                                                 " stays under the stability bound");
    }
    derived.courantSquared = float(k);
  }
  derived.dampingPerStep = dampingPerStep(desc.dampingPerSecond, 1.0 / derived.stepRate);
  if (derived.courantSquared > kSafeCourantSquared && derived.dampingPerStep == 1.0f)
    context.message(MessageSeverity::warning,
                    "WaveSim: k = " + number(derived.courantSquared) +
                        " without damping: at k = 0.5 the checkerboard mode grows linearly; keep k <= 0.49");
  return derived;
}

Status checkFormat(const detail::ContextState& context, VkFormat format, VkFormatFeatureFlags needed,
                   const char* formatName, const char* use) {
  VkFormatProperties properties{};
  context.vk.vkGetPhysicalDeviceFormatProperties(context.physicalDevice, format, &properties);
  if ((properties.optimalTilingFeatures & needed) != needed)
    return Status::error(ErrorCode::unsupportedFormat,
                         std::string("WaveSim: this device lacks ") + use + " for " + formatName);
  return {};
}

Status checkFormats(const detail::ContextState& context, const WaveSimDesc& desc) {
  constexpr VkFormatFeatureFlags transfer = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT | VK_FORMAT_FEATURE_TRANSFER_DST_BIT;
  if (Status s = checkFormat(context, VK_FORMAT_R32_SFLOAT, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | transfer,
                             "VK_FORMAT_R32_SFLOAT", "storage images (the heights)");
      !s)
    return s;
  if (Status s = checkFormat(context, VK_FORMAT_R8_UINT, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | transfer,
                             "VK_FORMAT_R8_UINT", "storage images (the obstacle mask)");
      !s)
    return s;
  if (Status s = checkFormat(context, VK_FORMAT_R16G16B16A16_SFLOAT,
                             VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT,
                             "VK_FORMAT_R16G16B16A16_SFLOAT", "filtered sampling and storage (the published surface)");
      !s)
    return s;
  if (desc.blendFormat != VK_FORMAT_UNDEFINED) {
    const char* name = desc.blendFormat == VK_FORMAT_R16_SFLOAT ? "VK_FORMAT_R16_SFLOAT" : "VK_FORMAT_R16G16B16A16_SFLOAT";
    if (Status s = checkFormat(context, desc.blendFormat,
                               VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT | VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT |
                                   VK_FORMAT_FEATURE_TRANSFER_DST_BIT,
                               name, "blended color attachments and storage (the blend image)");
        !s)
      return s;
  }
  return {};
}

Status checkPosition(const char* what, float x, float y, uint32_t width, uint32_t height) {
  if (!isFiniteNumber(x) || !isFiniteNumber(y))
    return invalid(std::string(what) + " at (" + number(x) + ", " + number(y) + "): not finite");
  if (x < 0.0f || y < 0.0f || x > float(width) || y > float(height))
    return invalid(std::string(what) + " at (" + number(x) + ", " + number(y) + ") is outside the " +
                   std::to_string(width) + " x " + std::to_string(height) + " grid (positions are in cells, [0, " +
                   std::to_string(width) + "] x [0, " + std::to_string(height) + "])");
  return {};
}

bool samePose(const WaveBody& a, const WaveBody& b) {
  return a.x == b.x && a.y == b.y && a.heading == b.heading && a.halfLength == b.halfLength &&
         a.halfWidth == b.halfWidth && a.depth == b.depth;
}

gpu::WaveFootprintData toGpu(const reference::WaveFootprint& f) {
  // reach: the footprint's box plus a cell of margin, beyond which footprintValue (wave_common.glsl) is 0.
  return {f.x, f.y, f.cosHeading, f.sinHeading, f.inverseRadiusX, f.inverseRadiusY, f.scale,
          std::max(f.extentX, f.extentY) + 1.0f};
}

}  // namespace

struct WaveSim::State {
  detail::ContextState* context = nullptr;
  WaveSimDesc desc;
  Derived derived;
  float mur = 0, murDiagonal = 0;
  uint32_t footprintCapacity = 0;  // per frame slot

  // Two pairs of height images: the one-step path ping-pongs within a pair ([current] holds h and
  // [current ^ 1] h_prev); a blocked dispatch reads one pair and writes the other. heights[2..3] exist
  // only when blocking is on.
  detail::GpuImage heights[4];
  uint32_t heightCount = 2;
  detail::GpuImage mask;
  detail::GpuImage cellFactors;      // R32F: sigma per cell, kWaveObstacleFactor in obstacle cells
  detail::GpuImage surfaceImage;
  detail::GpuImage blend;
  VkSampler sampler = VK_NULL_HANDLE;
  detail::GpuBuffer counter;         // device local: the GPU's running count of non-finite cells
  detail::GpuBuffer counterReadback; // host visible: one uint32 per frame slot
  detail::GpuBuffer footprints;      // host visible: footprintCapacity per frame slot
  detail::GpuBuffer stateUpload;     // host visible, allocated by the first setState: 2 * cells floats per slot
  detail::GpuBuffer maskUpload;      // host visible, allocated by the first setObstacles: cells bytes per slot

  // The one-step path (derived.substeps == 1), [cell factors]: only the variants the description can
  // use are made. The first step of a record counts non-finite cells (kWaveBlockFlagCount), the others
  // do not.
  detail::ComputePipeline step[2];
  detail::ComputePipeline blocked;   // derived.substeps > 1
  detail::ComputePipeline disturb, publish;
  VkDescriptorPool stepPool = VK_NULL_HANDLE, disturbPool = VK_NULL_HANDLE, publishPool = VK_NULL_HANDLE;
  VkDescriptorSet stepSets[4]{};     // [i]: h = heights[i], h_prev = heights[i ^ 1] (one-step or blocked)
  VkDescriptorSet publishSets[4]{};
  VkDescriptorSet disturbSets[2]{};  // [pair]
  const detail::ComputePipeline& stepLayoutSource() const {
    if (blocked.pipeline != VK_NULL_HANDLE) return blocked;
    return step[0].pipeline != VK_NULL_HANDLE ? step[0] : step[1];
  }

  WaveSurface surface;
  uint32_t current = 0;              // heights[current] holds h, heights[current ^ 1] h_prev
  uint64_t frame = 0;
  uint64_t steps = 0;
  double accumulator = 0;
  bool initialized = false;          // the first record cleared everything
  bool maskInitialized = false;      // the mask left UNDEFINED (a copy may come before the first record)
  bool capReported = false;
  ImageState blendState;
  uint32_t nonFiniteCached = 0;

  // Host-side queues, landed by the next record.
  std::vector<WaveDrop> drops;
  struct Body {
    bool present = false;
    bool placed = false;  // `applied` is pressed into the water
    WaveBody applied;
    WaveBody pending;
    bool hasPending = false;
    bool lift = false;    // removed: `applied` gives its volume back at the next record
  };
  std::vector<Body> bodies;
  std::vector<float> pendingState;  // h then h_prev
  bool statePending = false;
  std::vector<uint8_t> pendingMask;
  bool maskPending = false;
  bool obstaclesActive = false;
  bool maskChanged = false;  // the next record zeroes obstacle cells over the whole grid
  bool factorsDirty = true;  // the cell factor image needs baking (at the first record and after a mask change)

  bool anyEdge(WaveBoundary mode) const {
    const WaveEdges& e = desc.edges;
    return e.xMin == mode || e.xMax == mode || e.yMin == mode || e.yMax == mode;
  }
  bool useFactors() const { return obstaclesActive || anyEdge(WaveBoundary::sponge); }

  size_t cells() const { return size_t(desc.width) * desc.height; }

  ~State() {
    if (context == nullptr) return;
    const detail::ContextState& c = *context;
    for (VkDescriptorPool pool : {stepPool, disturbPool, publishPool})
      if (pool != VK_NULL_HANDLE) c.vk.vkDestroyDescriptorPool(c.device, pool, c.allocator);
    for (detail::ComputePipeline* p : {&step[0], &step[1], &blocked, &disturb, &publish})
      detail::destroy(c, *p);
    if (sampler != VK_NULL_HANDLE) c.vk.vkDestroySampler(c.device, sampler, c.allocator);
    for (detail::GpuImage* image : {&heights[0], &heights[1], &heights[2], &heights[3], &mask, &cellFactors, &surfaceImage, &blend})
      detail::destroy(c, *image);
    for (detail::GpuBuffer* buffer : {&counter, &counterReadback, &footprints, &stateUpload, &maskUpload})
      detail::destroy(c, *buffer);
  }

  Status createResources();
  Status createPipelines();
  void initialize(VkCommandBuffer cmd);
  bool upload(VkCommandBuffer cmd, uint32_t slot);
  // Footprints queued for this record, written into the frame slot's ring by disturbances().
  struct Landing {
    uint32_t firstFootprint = 0, footprintCount = 0;
    bool dispatched = false;  // the disturbance pass ran (else the footprints, if any, are still to land)
  };
  Landing disturbances(VkCommandBuffer cmd, uint32_t slot, bool stateUploaded, bool mayDefer);
  void runSteps(VkCommandBuffer cmd, uint32_t count, const Landing& landing);
  void publishSurface(VkCommandBuffer cmd);
  ImageState surfaceBefore() const { return frame == 0 ? ImageState{} : desc.publishedState; }
  void recordFrame(VkCommandBuffer cmd, uint32_t count, const WaveTimestamps* timestamps);
};

Status WaveSim::State::createResources() {
  const detail::ContextState& c = *context;
  const uint32_t w = desc.width, h = desc.height;
  // Every image is one level of the grid's size.
  auto image = [&](VkFormat format, VkImageUsageFlags usage, const char* name, detail::GpuImage& out) -> Status {
    detail::ImageDesc d;
    d.format = format;
    d.width = w;
    d.height = h;
    d.usage = usage;
    d.name = name;
    Result<detail::GpuImage> created = detail::createImage(c, d);
    if (!created) return created.status();
    out = created.value();
    return {};
  };
  constexpr VkImageUsageFlags storage = VK_IMAGE_USAGE_STORAGE_BIT;
  heightCount = derived.substeps > 1 ? 4 : 2;
  for (uint32_t i = 0; i < heightCount; ++i)
    if (Status s = image(VK_FORMAT_R32_SFLOAT, storage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         "WaveSim height", heights[i]);
        !s)
      return s;
  if (Status s = image(VK_FORMAT_R8_UINT, storage | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "WaveSim obstacle mask", mask); !s)
    return s;
  if (Status s = image(VK_FORMAT_R32_SFLOAT, storage | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "WaveSim cell factors", cellFactors);
      !s)
    return s;
  if (Status s = image(VK_FORMAT_R16G16B16A16_SFLOAT, storage | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                       "WaveSim published surface", surfaceImage);
      !s)
    return s;
  if (desc.blendFormat != VK_FORMAT_UNDEFINED) {
    if (Status s = image(desc.blendFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | storage | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                         "WaveSim blend image", blend);
        !s)
      return s;
  }

  VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  info.magFilter = VK_FILTER_LINEAR;
  info.minFilter = VK_FILTER_LINEAR;
  info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  const bool periodicX = desc.edges.xMin == WaveBoundary::periodic;
  const bool periodicY = desc.edges.yMin == WaveBoundary::periodic;
  info.addressModeU = periodicX ? VK_SAMPLER_ADDRESS_MODE_REPEAT : VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.addressModeV = periodicY ? VK_SAMPLER_ADDRESS_MODE_REPEAT : VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  info.maxLod = 0.0f;
  VkResult result = detail::nullOnFailure(c.vk.vkCreateSampler(c.device, &info, c.allocator, &sampler), sampler);
  if (result != VK_SUCCESS) return Status::vulkan(result, "vkCreateSampler(WaveSim surface)");

  Result<detail::GpuBuffer> buffer =
      detail::createBuffer(c, 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                     VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           detail::MemoryUse::deviceLocal, "WaveSim non-finite counter");
  if (!buffer) return buffer.status();
  counter = buffer.value();
  buffer = detail::createBuffer(c, VkDeviceSize(4) * desc.framesInFlight, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                detail::MemoryUse::hostVisible, "WaveSim counter read-back");
  if (!buffer) return buffer.status();
  counterReadback = buffer.value();
  std::memset(counterReadback.mapped, 0, counterReadback.size);
  footprintCapacity = glint::footprintCapacity(desc);
  buffer = detail::createBuffer(c, footprintRingBytes(desc), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                detail::MemoryUse::hostVisible, "WaveSim footprint ring");
  if (!buffer) return buffer.status();
  footprints = buffer.value();

  surface.image = surfaceImage.image;
  surface.view = surfaceImage.view;
  surface.sampler = sampler;
  surface.width = w;
  surface.height = h;
  surface.state = desc.publishedState;
  drops.reserve(desc.maxDropsPerFrame);
  bodies.resize(desc.maxBodies);
  return {};
}

Status WaveSim::State::createPipelines() {
  const detail::ContextState& c = *context;
  WaveSpecialization specialization;
  specialization.width = int32_t(desc.width);
  specialization.height = int32_t(desc.height);
  specialization.edgeXMin = uint32_t(desc.edges.xMin);
  specialization.edgeXMax = uint32_t(desc.edges.xMax);
  specialization.edgeYMin = uint32_t(desc.edges.yMin);
  specialization.edgeYMax = uint32_t(desc.edges.yMax);
  specialization.spongeWidth = int32_t(std::max(desc.spongeWidth, 1u));

  auto build = [&](const char* name, std::span<const uint32_t> spirv,
                   std::span<const VkDescriptorSetLayoutBinding> bindings, uint32_t pushSize,
                   const WaveSpecialization& values, detail::ComputePipeline& out) -> Status {
    detail::ComputePipelineDesc pipeline;
    pipeline.name = name;
    pipeline.spirv = spirv;
    pipeline.bindings = bindings;
    pipeline.pushConstantSize = pushSize;
    pipeline.specializationEntries = kSpecializationEntries;
    pipeline.specializationData = &values;
    pipeline.specializationSize = sizeof values;
    Result<detail::ComputePipeline> created = detail::createComputePipeline(c, pipeline);
    if (!created) return created.status();
    out = created.value();
    return {};
  };

  const VkDescriptorSetLayoutBinding stepBindings[] = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)};
  const VkDescriptorSetLayoutBinding blockedBindings[] = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
      detail::computeBinding(4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(5, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(6, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(7, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER)};
  const bool blocking = derived.substeps > 1;
  std::span<const VkDescriptorSetLayoutBinding> stepSpan = stepBindings;
  if (blocking) {
    // One pipeline serves every dispatch: each dispatch's step count and options are push constants
    // (the strips also compute substepsPerDispatch levels whatever the count, a specialization constant).
    stepSpan = blockedBindings;
    WaveSpecialization kernel = specialization;
    std::span<const uint32_t> blockedShader = spirv::wave_step_tiled_comp;  // kWaveGroupSize-square workgroups
    if (derived.blockedKernel == WaveBlockedKernel::registerStrips) {
      // A workgroup is one row of strips (Derived::stripGroup). The build without Mur's edge code when no
      // edge is absorbing, and the build with the fewest levels that covers the limit: 2 (a 3-cell
      // halo, about half the code of 4), 4 or 8 (about twice the code of 4).
      kernel.groupX = derived.stripGroup;
      kernel.groupY = 1;
      kernel.blockLevels = int32_t(derived.substeps);
      kernel.blockRows = int32_t(derived.stripRows);
      const bool absorbing = anyEdge(WaveBoundary::absorbing);
      const uint32_t levels = stripBuildLevels(derived.substeps);
      if (levels == 2)
        blockedShader = absorbing ? std::span<const uint32_t>(spirv::wave_step_blocked_two_levels_comp)
                                  : std::span<const uint32_t>(spirv::wave_step_blocked_two_levels_no_absorbing_comp);
      else if (levels == 4)
        blockedShader = absorbing ? std::span<const uint32_t>(spirv::wave_step_blocked_comp)
                                  : std::span<const uint32_t>(spirv::wave_step_blocked_no_absorbing_comp);
      else
        blockedShader = absorbing ? std::span<const uint32_t>(spirv::wave_step_blocked_eight_levels_comp)
                                  : std::span<const uint32_t>(spirv::wave_step_blocked_eight_levels_no_absorbing_comp);
    }
    if (Status s = build("WaveSim blocked step", blockedShader, blockedBindings, sizeof(gpu::WaveStepConstants),
                         kernel, blocked);
        !s)
      return s;
  } else {
    // Without a sponge the factor variants serve only obstacles; with one, only they are needed.
    // The build without Mur's edge writes when no edge is absorbing: smaller to create (wave_step.glsl).
    const std::span<const uint32_t> stepShader = anyEdge(WaveBoundary::absorbing)
                                                     ? std::span<const uint32_t>(spirv::wave_step_comp)
                                                     : std::span<const uint32_t>(spirv::wave_step_no_absorbing_comp);
    for (uint32_t factors = anyEdge(WaveBoundary::sponge) ? 1 : 0; factors < 2; ++factors) {
      WaveSpecialization variant = specialization;
      variant.cellFactors = factors != 0 ? VK_TRUE : VK_FALSE;
      if (Status s = build("WaveSim step", stepShader, stepBindings, sizeof(gpu::WaveStepConstants),
                           variant, step[factors]);
          !s)
        return s;
    }
  }

  const bool withBlend = desc.blendFormat != VK_FORMAT_UNDEFINED;
  // Bindings without gaps and in increasing order (the blend image last): heap corruption on lavapipe
  // 22.3 otherwise.
  std::vector<VkDescriptorSetLayoutBinding> disturbBindings = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
      detail::computeBinding(4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)};
  if (withBlend) disturbBindings.push_back(detail::computeBinding(5, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE));
  std::span<const uint32_t> disturbSpirv = spirv::wave_disturb_comp;
  if (desc.blendFormat == VK_FORMAT_R16_SFLOAT) disturbSpirv = spirv::wave_disturb_blend_r16f_comp;
  if (desc.blendFormat == VK_FORMAT_R16G16B16A16_SFLOAT) disturbSpirv = spirv::wave_disturb_blend_rgba16f_comp;
  if (Status s = build("WaveSim disturbances", disturbSpirv, disturbBindings, sizeof(gpu::WaveDisturbConstants),
                       specialization, disturb);
      !s)
    return s;

  const VkDescriptorSetLayoutBinding publishBindings[] = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE),
      detail::computeBinding(2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)};
  if (Status s = build("WaveSim publish", spirv::wave_publish_comp, publishBindings, 0, specialization, publish); !s)
    return s;

  // Descriptor sets for every (h, h_prev) placement, written once here and never again.
  Result<VkDescriptorPool> pool = detail::createDescriptorPool(c, stepSpan, heightCount, "WaveSim step");
  if (!pool) return pool.status();
  stepPool = pool.value();
  pool = detail::createDescriptorPool(c, publishBindings, heightCount, "WaveSim publish");
  if (!pool) return pool.status();
  publishPool = pool.value();
  pool = detail::createDescriptorPool(c, disturbBindings, heightCount / 2, "WaveSim disturbances");
  if (!pool) return pool.status();
  disturbPool = pool.value();

  for (uint32_t i = 0; i < heightCount; ++i) {
    // All step variants have identically defined set layouts, so these sets serve each of them.
    Result<VkDescriptorSet> set =
        detail::allocateDescriptorSet(c, stepPool, stepLayoutSource().setLayout, "WaveSim step");
    if (!set) return set.status();
    stepSets[i] = set.value();
    detail::DescriptorWriter writer(stepSets[i]);
    writer.storageImage(0, heights[i].view)
        .storageImage(1, heights[i ^ 1].view)
        .storageImage(2, cellFactors.view)
        .storageBuffer(3, counter.buffer);
    if (blocking) {
      const uint32_t out = (i & 2) ^ 2;  // the other pair
      writer.storageImage(4, heights[out].view)
          .storageImage(5, heights[out ^ 1].view)
          .storageImage(6, surfaceImage.view)
          .storageBuffer(7, footprints.buffer);
    }
    writer.update(c);
    set = detail::allocateDescriptorSet(c, publishPool, publish.setLayout, "WaveSim publish");
    if (!set) return set.status();
    publishSets[i] = set.value();
    detail::DescriptorWriter(publishSets[i])
        .storageImage(0, heights[i].view)
        .storageImage(1, heights[i ^ 1].view)
        .storageImage(2, surfaceImage.view)
        .update(c);
  }
  for (uint32_t pair = 0; pair < heightCount / 2; ++pair) {
    Result<VkDescriptorSet> set =
        detail::allocateDescriptorSet(c, disturbPool, disturb.setLayout, "WaveSim disturbances");
    if (!set) return set.status();
    disturbSets[pair] = set.value();
    detail::DescriptorWriter writer(disturbSets[pair]);
    writer.storageImage(0, heights[2 * pair].view)
        .storageImage(1, heights[2 * pair + 1].view)
        .storageImage(2, mask.view)
        .storageBuffer(3, footprints.buffer)
        .storageImage(4, cellFactors.view);
    if (withBlend) writer.storageImage(5, blend.view);
    writer.update(c);
  }
  return {};
}

Result<WaveSim> WaveSim::create(Context& context, const WaveSimDesc& desc) {
  detail::ContextState& c = context.state();
  Result<Derived> derived = checkDesc(c, desc);
  if (!derived) return derived.status();
  if (Status status = checkFormats(c, desc); !status) return status;

  auto state = std::make_unique<State>();
  state->context = &c;
  state->desc = desc;
  state->derived = derived.value();
  state->mur = reference::murCoefficient(state->derived.courantSquared);
  state->murDiagonal = reference::murDiagonalCoefficient(state->derived.courantSquared);
  // On failure the State's destructor releases whatever was made.
  if (Status status = state->createResources(); !status) return status;
  if (Status status = state->createPipelines(); !status) return status;
  return WaveSim(std::move(state));
}

WaveSim::WaveSim(std::unique_ptr<State> state) : state_(std::move(state)) {}
WaveSim::WaveSim(WaveSim&&) noexcept = default;
WaveSim& WaveSim::operator=(WaveSim&&) noexcept = default;
WaveSim::~WaveSim() = default;

// ---- recording -------------------------------------------------------------------------------------

void WaveSim::State::initialize(VkCommandBuffer cmd) {
  const detail::VulkanFunctions& vk = context->vk;
  std::vector<VkImageMemoryBarrier2> barriers;
  std::vector<VkImage> images;
  for (uint32_t i = 0; i < heightCount; ++i) images.push_back(heights[i].image);
  // The factors are baked before any step reads them; cleared only so that they have a defined layout.
  images.push_back(cellFactors.image);
  if (!maskInitialized) images.push_back(mask.image);
  if (blend.image != VK_NULL_HANDLE) images.push_back(blend.image);
  for (VkImage image : images) barriers.push_back(detail::imageBarrier(image, ImageState{}, kClearTarget));
  detail::pipelineBarrier(vk, cmd, barriers);

  const VkClearColorValue zero{};
  const VkImageSubresourceRange range = detail::colorRange();
  for (VkImage image : images) vk.vkCmdClearColorImage(cmd, image, kClearTarget.layout, &zero, 1, &range);
  vk.vkCmdFillBuffer(cmd, counter.buffer, 0, VK_WHOLE_SIZE, 0);

  // Heights and mask go to GENERAL for the passes; the blend image waits in kClearTarget for the
  // disturbance pass of this record.
  barriers.clear();
  for (VkImage image : images)
    if (image != blend.image) barriers.push_back(detail::imageBarrier(image, kClearTarget, kComputeStorage));
  const VkMemoryBarrier2 counterCleared = detail::memoryBarrier(
      VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  detail::pipelineBarrier(vk, cmd, barriers, std::span(&counterCleared, 1));
  if (blend.image != VK_NULL_HANDLE) blendState = kClearTarget;
  maskInitialized = true;
  initialized = true;
}

// Copies what setState and setObstacles queued into this frame's upload slots and records the copies.
// Returns whether the state was replaced.
bool WaveSim::State::upload(VkCommandBuffer cmd, uint32_t slot) {
  if (!statePending && !maskPending) return false;
  const detail::VulkanFunctions& vk = context->vk;
  std::vector<VkImage> targets;
  if (statePending) targets = {heights[current].image, heights[current ^ 1].image};
  if (maskPending) targets.push_back(mask.image);
  std::vector<VkImageMemoryBarrier2> barriers;
  for (VkImage image : targets) barriers.push_back(detail::imageBarrier(image, kAfterPasses, kCopyTarget));
  detail::pipelineBarrier(vk, cmd, barriers);

  VkBufferImageCopy copy{};
  copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.imageExtent = {desc.width, desc.height, 1};
  const bool stateReplaced = statePending;
  if (statePending) {
    const VkDeviceSize slotBytes = VkDeviceSize(cells()) * 2 * sizeof(float);
    const VkDeviceSize offset = slotBytes * slot;
    std::memcpy(static_cast<char*>(stateUpload.mapped) + offset, pendingState.data(), slotBytes);
    copy.bufferOffset = offset;
    vk.vkCmdCopyBufferToImage(cmd, stateUpload.buffer, heights[current].image, kCopyTarget.layout, 1, &copy);
    copy.bufferOffset = offset + slotBytes / 2;
    vk.vkCmdCopyBufferToImage(cmd, stateUpload.buffer, heights[current ^ 1].image, kCopyTarget.layout, 1, &copy);
    statePending = false;
  }
  if (maskPending) {
    const VkDeviceSize offset = VkDeviceSize(cells()) * slot;
    std::memcpy(static_cast<char*>(maskUpload.mapped) + offset, pendingMask.data(), cells());
    copy.bufferOffset = offset;
    vk.vkCmdCopyBufferToImage(cmd, maskUpload.buffer, mask.image, kCopyTarget.layout, 1, &copy);
    maskPending = false;
  }
  barriers.clear();
  for (VkImage image : targets) barriers.push_back(detail::imageBarrier(image, kCopyTarget, kComputeStorage));
  detail::pipelineBarrier(vk, cmd, barriers);
  return stateReplaced;
}

// Lands drops, moved bodies, the blend image and new obstacles, and bakes the cell factors when they
// are out of date. With mayDefer (a blocked step that lands them follows in this record:
// Derived::blockedFrame), footprints alone are left to that step, which adds them as it loads its
// strips or tiles: one dispatch fewer.
WaveSim::State::Landing WaveSim::State::disturbances(VkCommandBuffer cmd, uint32_t slot, bool stateReplaced,
                                                     bool mayDefer) {
  const detail::VulkanFunctions& vk = context->vk;
  const uint32_t w = desc.width, h = desc.height;
  // Footprints in the reference's order: drops, then each moved body's old and new pose.
  auto* ring = static_cast<gpu::WaveFootprintData*>(footprints.mapped) + size_t(footprintCapacity) * slot;
  uint32_t count = 0;
  reference::CellRect rect{int32_t(w), int32_t(h), 0, 0};
  auto add = [&](const reference::WaveFootprint& footprint) {
    const reference::FootprintCopies copies = reference::periodicCopies(footprint, w, h, desc.edges);
    for (uint32_t i = 0; i < copies.count; ++i) {
      const reference::WaveFootprint& f = copies.footprints[i];
      ring[count++] = toGpu(f);
      const reference::CellRect cellsTouched = reference::footprintCells(f, w, h);
      if (cellsTouched.empty()) continue;
      rect.x0 = std::min(rect.x0, cellsTouched.x0);
      rect.y0 = std::min(rect.y0, cellsTouched.y0);
      rect.x1 = std::max(rect.x1, cellsTouched.x1);
      rect.y1 = std::max(rect.y1, cellsTouched.y1);
    }
  };
  for (const WaveDrop& drop : drops) add(reference::dropFootprint(drop));
  drops.clear();
  // The same order as reference::WaveReference::pendingFootprints, so the sums round the same way.
  for (Body& body : bodies) {
    if (body.lift) {
      add(reference::bodyFootprint(body.applied, +1.0f, w, h, desc.edges));
      body.lift = false;
      body.placed = false;
    }
    if (!body.present || !body.hasPending) continue;
    if (!body.placed) {
      add(reference::bodyFootprint(body.pending, -1.0f, w, h, desc.edges));
    } else if (!samePose(body.applied, body.pending)) {
      add(reference::bodyFootprint(body.applied, +1.0f, w, h, desc.edges));
      add(reference::bodyFootprint(body.pending, -1.0f, w, h, desc.edges));
    }
    body.applied = body.pending;
    body.placed = true;
    body.hasPending = false;
  }

  Landing landing;
  landing.firstFootprint = footprintCapacity * slot;
  landing.footprintCount = rect.empty() ? 0 : count;
  const bool withBlend = blend.image != VK_NULL_HANDLE;
  const bool zeroObstacles = obstaclesActive && (maskChanged || stateReplaced);
  maskChanged = false;
  // Nothing reads the factors while there is neither a sponge nor an obstacle; a new mask dirties them.
  const bool bake = factorsDirty && useFactors();
  factorsDirty = false;
  const bool wholeGrid = withBlend || zeroObstacles || bake;
  if (wholeGrid) rect = {0, 0, int32_t(w), int32_t(h)};
  if (rect.empty()) return landing;
  if (mayDefer && !wholeGrid) return landing;

  if (withBlend) {
    const VkImageMemoryBarrier2 toCompute = detail::imageBarrier(blend.image, blendState, kComputeStorage);
    detail::pipelineBarrier(vk, cmd, std::span(&toCompute, 1));
  }
  detail::bindCompute(*context, cmd, disturb, disturbSets[current >> 1]);
  gpu::WaveDisturbConstants constants{};
  constants.originX = rect.x0;
  constants.originY = rect.y0;
  constants.sizeX = uint32_t(rect.x1 - rect.x0);
  constants.sizeY = uint32_t(rect.y1 - rect.y0);
  constants.firstFootprint = landing.firstFootprint;
  constants.footprintCount = landing.footprintCount;
  constants.blend = withBlend ? 1u : 0u;
  constants.obstacles = obstaclesActive ? 1u : 0u;
  constants.bakeFactors = bake ? 1u : 0u;
  constants.spongeStrength = desc.spongeStrength;
  constants.spongeInverseWidth = 1.0f / float(std::max(desc.spongeWidth, 1u));
  detail::pushConstants(*context, cmd, disturb, constants);
  vk.vkCmdDispatch(cmd, detail::divideRoundingUp(constants.sizeX, gpu::kWaveGroupSize),
                   detail::divideRoundingUp(constants.sizeY, gpu::kWaveGroupSize), 1);
  if (withBlend) {
    const VkImageMemoryBarrier2 toEngine = detail::imageBarrier(blend.image, kComputeStorage, kBlendHandOut);
    detail::pipelineBarrier(vk, cmd, std::span(&toEngine, 1));
    blendState = kBlendHandOut;
  }
  landing.dispatched = true;
  landing.footprintCount = 0;  // landed
  return landing;
}

void WaveSim::State::runSteps(VkCommandBuffer cmd, uint32_t count, const Landing& landing) {
  if (count == 0) return;
  const detail::VulkanFunctions& vk = context->vk;
  gpu::WaveStepConstants constants{};
  constants.courantSquared = derived.courantSquared;
  constants.dampingPerStep = derived.dampingPerStep;
  constants.murCoefficient = mur;
  constants.murDiagonalCoefficient = murDiagonal;
  const uint32_t factors = useFactors() ? 1 : 0;

  if (derived.substeps > 1) {
    const ImageState write{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                           VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
    const bool strips = derived.blockedKernel == WaveBlockedKernel::registerStrips;
    const uint32_t cellsX = strips ? derived.stripGroup * gpu::kWaveBlockStrip : gpu::kWaveBlockTile;  // per workgroup
    const uint32_t cellsY = strips ? derived.stripRows : gpu::kWaveBlockTile;
    const uint32_t groupsX = detail::divideRoundingUp(desc.width, cellsX);
    const uint32_t groupsY = detail::divideRoundingUp(desc.height, cellsY);
    vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, blocked.pipeline);
    // The steps in as few dispatches as the substep limit allows, spread evenly (7 at a limit of 4:
    // 4 + 3), since each dispatch pays for its halo.
    uint32_t dispatches = detail::divideRoundingUp(count, derived.substeps);
    uint32_t remaining = count;
    // When the last dispatch publishes (Derived::blockedFrame), every dispatch binds the surface for
    // writing, so it is in GENERAL throughout, its earlier readers done. (A build that never publishes
    // does not use the binding.)
    const bool publishes = derived.blockedFrame;
    if (publishes) {
      const VkImageMemoryBarrier2 toWrite = detail::imageBarrier(surfaceImage.image, surfaceBefore(), write);
      detail::pipelineBarrier(vk, cmd, std::span(&toWrite, 1));
    }
    for (uint32_t d = 0; d < dispatches; ++d) {
      const uint32_t n = detail::divideRoundingUp(remaining, dispatches - d);
      const bool firstDispatch = d == 0, lastDispatch = d + 1 == dispatches;
      const bool publishNow = lastDispatch && publishes;
      // Each dispatch reads what the previous one wrote and writes what it read.
      if (!firstDispatch) detail::computeToComputeBarrier(vk, cmd);
      constants.substeps = n;
      constants.flags = (firstDispatch ? gpu::kWaveBlockFlagCount : 0u) | (factors ? gpu::kWaveBlockFlagFactors : 0u) |
                        (publishNow ? gpu::kWaveBlockFlagPublish : 0u);
      constants.firstFootprint = landing.firstFootprint;
      constants.footprintCount = 0;
      if (firstDispatch && landing.footprintCount > 0) {
        constants.flags |= gpu::kWaveBlockFlagFootprints;
        constants.footprintCount = landing.footprintCount;
      }
      detail::pushConstants(*context, cmd, blocked, constants);
      vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, blocked.layout, 0, 1, &stepSets[current], 0,
                                 nullptr);
      vk.vkCmdDispatch(cmd, groupsX, groupsY, 1);
      current = (current & 2) ^ 2;
      remaining -= n;
    }
    if (publishes) {
      const VkImageMemoryBarrier2 toReaders = detail::imageBarrier(surfaceImage.image, write, desc.publishedState);
      detail::pipelineBarrier(vk, cmd, std::span(&toReaders, 1));
    }
    steps += count;
    return;
  }

  // Each invocation of the one-step pass advances a column of kWaveStepRows cells.
  const uint32_t groupsX = detail::divideRoundingUp(desc.width, gpu::kWaveGroupSize);
  const uint32_t groupsY = detail::divideRoundingUp(desc.height, gpu::kWaveGroupSize * gpu::kWaveStepRows);
  for (uint32_t i = 0; i < count; ++i) {
    // Each step reads what the previous one wrote and overwrites what it read.
    if (i > 0) detail::computeToComputeBarrier(vk, cmd);
    if (i < 2) {
      const detail::ComputePipeline& pipeline = step[factors];
      if (i == 0) vk.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
      constants.flags = i == 0 ? gpu::kWaveBlockFlagCount : 0u;
      detail::pushConstants(*context, cmd, pipeline, constants);
    }
    vk.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, stepLayoutSource().layout, 0, 1,
                               &stepSets[current], 0, nullptr);
    vk.vkCmdDispatch(cmd, groupsX, groupsY, 1);
    current ^= 1;
  }
  steps += count;
}

void WaveSim::State::publishSurface(VkCommandBuffer cmd) {
  const detail::VulkanFunctions& vk = context->vk;
  // The previous frame's readers (desc.publishedState) finish before this frame's write; the first
  // time there is nothing to keep.
  const ImageState before = surfaceBefore();
  const ImageState write{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                         VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
  const VkImageMemoryBarrier2 toWrite = detail::imageBarrier(surfaceImage.image, before, write);
  const VkMemoryBarrier2 heightsWritten = detail::memoryBarrier(
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
  detail::pipelineBarrier(vk, cmd, std::span(&toWrite, 1), std::span(&heightsWritten, 1));
  detail::bindCompute(*context, cmd, publish, publishSets[current]);
  vk.vkCmdDispatch(cmd, detail::divideRoundingUp(desc.width, gpu::kWaveGroupSize),
                   detail::divideRoundingUp(desc.height, gpu::kWaveGroupSize * gpu::kWaveStepRows), 1);
  const VkImageMemoryBarrier2 toReaders = detail::imageBarrier(surfaceImage.image, write, desc.publishedState);
  detail::pipelineBarrier(vk, cmd, std::span(&toReaders, 1));
}

void WaveSim::State::recordFrame(VkCommandBuffer cmd, uint32_t count, const WaveTimestamps* timestamps) {
  const detail::VulkanFunctions& vk = context->vk;
  auto stamp = [&](uint32_t offset) {
    if (timestamps != nullptr && timestamps->pool != VK_NULL_HANDLE)
      vk.vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, timestamps->pool,
                              timestamps->firstQuery + offset);
  };
  stamp(0);
  const uint32_t slot = uint32_t(frame % desc.framesInFlight);
  // This slot was last written by the record framesInFlight frames ago, which has completed.
  if (frame >= desc.framesInFlight) nonFiniteCached = static_cast<const uint32_t*>(counterReadback.mapped)[slot];

  const bool first = !initialized;
  if (first) {
    initialize(cmd);
  } else {
    // The previous frame's passes and copies (and any copy the engine or a tool made from the state
    // images) finish before this frame's.
    const VkMemoryBarrier2 previous = detail::memoryBarrier(
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT |
            VK_ACCESS_2_TRANSFER_WRITE_BIT);
    detail::pipelineBarrier(vk, cmd, {}, std::span(&previous, 1));
  }
  const bool stateReplaced = upload(cmd, slot);
  // With a blocked step that does (Derived::blockedFrame), footprints land in the first step dispatch and
  // the last one publishes: a frame of steps is then as many dispatches as its steps need (one for the
  // seed's two) and nothing else.
  const bool inSteps = derived.blockedFrame && count > 0;
  const Landing landing = disturbances(cmd, slot, stateReplaced, inSteps);
  if (landing.dispatched && count > 0) detail::computeToComputeBarrier(vk, cmd);
  runSteps(cmd, count, landing);
  stamp(1);
  if (!inSteps && (first || landing.dispatched || stateReplaced || count > 0)) publishSurface(cmd);
  stamp(2);

  // The counter: the steps' atomics, then a copy into this frame's read-back slot for the host.
  const VkMemoryBarrier2 counted = detail::memoryBarrier(
      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
      VK_ACCESS_2_TRANSFER_READ_BIT);
  detail::pipelineBarrier(vk, cmd, {}, std::span(&counted, 1));
  const VkBufferCopy copy{0, VkDeviceSize(4) * slot, 4};
  vk.vkCmdCopyBuffer(cmd, counter.buffer, counterReadback.buffer, 1, &copy);
  const VkMemoryBarrier2 toHost = detail::memoryBarrier(VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  detail::pipelineBarrier(vk, cmd, {}, std::span(&toHost, 1));
  ++frame;
}

uint32_t WaveSim::record(VkCommandBuffer cmd, double frameSeconds, const WaveTimestamps* timestamps) {
  State& s = *state_;
  if (!std::isfinite(frameSeconds) || frameSeconds < 0) frameSeconds = 0;
  s.accumulator += frameSeconds;
  // A hair of slack so that a frame of exactly n / stepRate seconds runs n steps despite rounding.
  double due = std::floor(s.accumulator * s.derived.stepRate + 1e-6);
  uint32_t count = 0;
  if (due > double(s.desc.maxStepsPerFrame)) {
    count = s.desc.maxStepsPerFrame;
    s.accumulator = 0;
    if (!s.capReported) {
      s.capReported = true;
      s.context->message(MessageSeverity::warning,
                         "WaveSim: a frame needed " + number(due) + " steps, more than maxStepsPerFrame = " +
                             std::to_string(s.desc.maxStepsPerFrame) +
                             "; the rest of the frame time is dropped (reported once)");
    }
  } else {
    count = uint32_t(due);
    s.accumulator = std::max(0.0, s.accumulator - double(count) / s.derived.stepRate);
  }
  s.recordFrame(cmd, count, timestamps);
  return count;
}

void WaveSim::recordSteps(VkCommandBuffer cmd, uint32_t steps, const WaveTimestamps* timestamps) {
  state_->recordFrame(cmd, steps, timestamps);
}

// ---- host-side queues -------------------------------------------------------------------------------

Status WaveSim::addDrop(const WaveDrop& drop) {
  State& s = *state_;
  if (Status status = checkPosition("WaveSim::addDrop: a drop", drop.x, drop.y, s.desc.width, s.desc.height); !status)
    return status;
  if (!(isFiniteNumber(drop.radius) && drop.radius > 0.0f))
    return invalid("WaveSim::addDrop: radius = " + number(drop.radius) + ": must be a positive number of cells");
  if (!isFiniteNumber(drop.amplitude)) return invalid("WaveSim::addDrop: amplitude = " + number(drop.amplitude) + ": not finite");
  if (s.drops.size() >= s.desc.maxDropsPerFrame)
    return invalid("WaveSim::addDrop: " + std::to_string(s.drops.size()) +
                   " drops already queued for the next record (WaveSimDesc.maxDropsPerFrame = " +
                   std::to_string(s.desc.maxDropsPerFrame) + ")");
  s.drops.push_back(drop);
  return {};
}

Status WaveSim::setBody(uint32_t index, const WaveBody& body) {
  State& s = *state_;
  if (index >= s.bodies.size())
    return invalid("WaveSim::setBody: index = " + std::to_string(index) +
                   ": out of range (WaveSimDesc.maxBodies = " + std::to_string(s.bodies.size()) + ")");
  if (Status status = checkPosition("WaveSim::setBody: a body", body.x, body.y, s.desc.width, s.desc.height); !status)
    return status;
  if (!isFiniteNumber(body.heading) || !isFiniteNumber(body.depth))
    return invalid("WaveSim::setBody: heading = " + number(body.heading) + ", depth = " + number(body.depth) +
                   ": not finite");
  if (!(isFiniteNumber(body.halfLength) && body.halfLength > 0.0f && isFiniteNumber(body.halfWidth) &&
        body.halfWidth > 0.0f))
    return invalid("WaveSim::setBody: halfLength = " + number(body.halfLength) + ", halfWidth = " +
                   number(body.halfWidth) + ": must be positive numbers of cells");
  State::Body& slot = s.bodies[index];
  slot.present = true;
  slot.pending = body;
  slot.hasPending = true;
  return {};
}

Status WaveSim::removeBody(uint32_t index) {
  State& s = *state_;
  if (index >= s.bodies.size())
    return invalid("WaveSim::removeBody: index = " + std::to_string(index) +
                   ": out of range (WaveSimDesc.maxBodies = " + std::to_string(s.bodies.size()) + ")");
  State::Body& body = s.bodies[index];
  body.present = false;
  body.hasPending = false;
  body.lift = body.placed;  // lifted out at the next record: the water gets its volume back
  return {};
}

Status WaveSim::setState(std::span<const float> height, std::span<const float> previousHeight) {
  State& s = *state_;
  const size_t cells = s.cells();
  if (height.size() != cells)
    return invalid("WaveSim::setState: " + std::to_string(height.size()) + " heights given; the " +
                   std::to_string(s.desc.width) + " x " + std::to_string(s.desc.height) + " grid needs " +
                   std::to_string(cells));
  if (!previousHeight.empty() && previousHeight.size() != cells)
    return invalid("WaveSim::setState: " + std::to_string(previousHeight.size()) +
                   " previous heights given; the grid needs " + std::to_string(cells) + " (or none: at rest)");
  for (size_t i = 0; i < cells; ++i) {
    if (!isFiniteNumber(height[i]))
      return invalid("WaveSim::setState: height[" + std::to_string(i) + "] (cell " + std::to_string(i % s.desc.width) +
                     ", " + std::to_string(i / s.desc.width) + ") = " + number(height[i]) + ": not finite");
    if (!previousHeight.empty() && !isFiniteNumber(previousHeight[i]))
      return invalid("WaveSim::setState: previousHeight[" + std::to_string(i) + "] = " + number(previousHeight[i]) +
                     ": not finite");
  }
  if (s.stateUpload.buffer == VK_NULL_HANDLE) {
    Result<detail::GpuBuffer> buffer =
        detail::createBuffer(*s.context, VkDeviceSize(cells) * 2 * sizeof(float) * s.desc.framesInFlight,
                             VK_BUFFER_USAGE_TRANSFER_SRC_BIT, detail::MemoryUse::hostVisible, "WaveSim state upload");
    if (!buffer) return buffer.status();
    s.stateUpload = buffer.value();
  }
  s.pendingState.resize(cells * 2);
  std::copy(height.begin(), height.end(), s.pendingState.begin());
  if (previousHeight.empty())
    std::copy(height.begin(), height.end(), s.pendingState.begin() + cells);
  else
    std::copy(previousHeight.begin(), previousHeight.end(), s.pendingState.begin() + cells);
  s.statePending = true;
  return {};
}

Status WaveSim::setObstacles(std::span<const uint8_t> mask) {
  State& s = *state_;
  const size_t cells = s.cells();
  if (mask.size() != cells)
    return invalid("WaveSim::setObstacles: a mask of " + std::to_string(mask.size()) + " bytes; the " +
                   std::to_string(s.desc.width) + " x " + std::to_string(s.desc.height) + " grid needs " +
                   std::to_string(cells));
  if (s.maskUpload.buffer == VK_NULL_HANDLE) {
    Result<detail::GpuBuffer> buffer =
        detail::createBuffer(*s.context, VkDeviceSize(cells) * s.desc.framesInFlight, VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                             detail::MemoryUse::hostVisible, "WaveSim obstacle upload");
    if (!buffer) return buffer.status();
    s.maskUpload = buffer.value();
  }
  s.pendingMask.assign(mask.begin(), mask.end());
  s.maskPending = true;
  s.obstaclesActive = std::any_of(mask.begin(), mask.end(), [](uint8_t v) { return v != 0; });
  s.maskChanged = true;
  s.factorsDirty = true;
  return {};
}

void WaveSim::clearObstacles() {
  State& s = *state_;
  s.maskPending = false;
  s.obstaclesActive = false;
  s.maskChanged = false;
  s.factorsDirty = true;
}

Status WaveSim::recordObstacleCopy(VkCommandBuffer cmd, const WaveObstacleImage& source) {
  State& s = *state_;
  if (source.image == VK_NULL_HANDLE) return invalid("WaveObstacleImage.image is VK_NULL_HANDLE");
  const VkFormat f = source.format;
  if (f != VK_FORMAT_R8_UNORM && f != VK_FORMAT_R8_UINT && f != VK_FORMAT_R8_SNORM && f != VK_FORMAT_R8_SINT &&
      f != VK_FORMAT_R8_SRGB)
    return Status::error(ErrorCode::unsupportedFormat, "WaveObstacleImage.format = " + std::to_string(f) +
                                                           ": must be a one-byte format (VK_FORMAT_R8_*)");
  if ((source.usage & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) == 0)
    return invalid("WaveObstacleImage.usage = " + std::to_string(source.usage) +
                   ": the image must be created with VK_IMAGE_USAGE_TRANSFER_SRC_BIT (it is copied from)");
  if (source.width != s.desc.width || source.height != s.desc.height)
    return invalid("WaveObstacleImage: a mask of " + std::to_string(source.width) + " x " +
                   std::to_string(source.height) + "; the grid is " + std::to_string(s.desc.width) + " x " +
                   std::to_string(s.desc.height));
  // The image is handed back in the state it came in (copied from in TRANSFER_SRC_OPTIMAL between).
  if (std::string problem = detail::handBackProblem(*s.context, source.state, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                                    "WaveObstacleImage.state", "the mask");
      !problem.empty())
    return invalid(problem);

  const detail::VulkanFunctions& vk = s.context->vk;
  const VkImageSubresourceRange sourceRange = detail::colorRange(source.mipLevel, 1, source.arrayLayer, 1);
  const ImageState copySource{VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                              VK_ACCESS_2_TRANSFER_READ_BIT};
  // The mask's earlier readers (steps, disturbances) and writers (uploads, copies) finish first.
  const ImageState maskBefore = s.maskInitialized ? kAfterPasses : ImageState{};
  detail::pipelineBarrier(vk, cmd,
                          {detail::imageBarrier(source.image, source.state, copySource, sourceRange),
                           detail::imageBarrier(s.mask.image, maskBefore, kCopyTarget)});
  VkImageCopy region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, source.mipLevel, source.arrayLayer, 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.extent = {s.desc.width, s.desc.height, 1};
  vk.vkCmdCopyImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, s.mask.image, kCopyTarget.layout, 1,
                    &region);
  detail::pipelineBarrier(vk, cmd,
                          {detail::imageBarrier(source.image, copySource, source.state, sourceRange),
                           detail::imageBarrier(s.mask.image, kCopyTarget, kComputeStorage)});
  s.maskInitialized = true;
  s.maskPending = false;  // this copy is newer than any queued host mask
  s.obstaclesActive = true;
  s.maskChanged = true;
  s.factorsDirty = true;
  return {};
}

// ---- queries ----------------------------------------------------------------------------------------

const WaveSurface& WaveSim::surface() const { return state_->surface; }

WaveBlendTarget WaveSim::blendTarget() const {
  const State& s = *state_;
  WaveBlendTarget target;
  if (s.blend.image == VK_NULL_HANDLE) return target;
  target.image = s.blend.image;
  target.view = s.blend.view;
  target.format = s.blend.format;
  target.width = s.desc.width;
  target.height = s.desc.height;
  target.state = kBlendHandOut;
  return target;
}

WaveStateImages WaveSim::stateImages() const {
  const State& s = *state_;
  WaveStateImages images;
  images.current = s.heights[s.current].image;
  images.previous = s.heights[s.current ^ 1].image;
  images.width = s.desc.width;
  images.height = s.desc.height;
  images.state = kComputeStorage;
  return images;
}

uint32_t WaveSim::nonFiniteCells() const { return state_->nonFiniteCached; }

uint32_t WaveSim::nonFiniteCellsWhenIdle() const {
  const State& s = *state_;
  if (s.frame == 0) return 0;
  return static_cast<const uint32_t*>(s.counterReadback.mapped)[(s.frame - 1) % s.desc.framesInFlight];
}

Status WaveSim::setPhysics(float waveSpeed, float dampingPerSecond) {
  State& s = *state_;
  WaveSimDesc desc = s.desc;
  if (desc.courantSquared != 0.0f && waveSpeed != 0.0f)
    return invalid("WaveSim::setPhysics: waveSpeed = " + number(waveSpeed) +
                   ": this simulation was given k directly (courantSquared); pass 0");
  desc.waveSpeed = desc.courantSquared != 0.0f ? desc.waveSpeed : waveSpeed;
  desc.dampingPerSecond = dampingPerSecond;
  Result<Derived> derived = checkDesc(*s.context, desc);
  if (!derived) return derived.status();
  s.desc = desc;
  s.derived = derived.value();
  s.mur = reference::murCoefficient(s.derived.courantSquared);
  s.murDiagonal = reference::murDiagonalCoefficient(s.derived.courantSquared);
  return {};
}

float WaveSim::courantSquared() const { return state_->derived.courantSquared; }
float WaveSim::dampingPerStep() const { return state_->derived.dampingPerStep; }
double WaveSim::stepRate() const { return state_->derived.stepRate; }
uint64_t WaveSim::stepsRecorded() const { return state_->steps; }
uint64_t WaveSim::framesRecorded() const { return state_->frame; }
uint32_t WaveSim::substepsPerDispatch() const { return state_->derived.substeps; }
WaveBlockedKernel WaveSim::blockedKernel() const { return state_->derived.blockedKernel; }
uint32_t WaveSim::stripRows() const { return state_->derived.stripRows; }

}  // namespace glint
