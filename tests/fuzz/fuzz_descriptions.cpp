// Fuzz target: the descriptions of glint's objects, WaveSimDesc, SpecularLutDesc and
// ToksvigMipGeneratorDesc, built field by field from raw bytes (any value of each field's type, so that
// every limit and the overflow just past it is reachable) and handed to the object's create on the
// device (lavapipe, no validation layer: refused descriptions must be refused by glint itself). The
// contract each header states:
// - refused: invalidArgument, unsupportedFormat or missingFeature with a message naming the
//   description (and so the field), or outOfMemory; and nothing left allocated (LeakSanitizer);
// - accepted: the object is what was asked for (sizes, levels, parameters in range).
// Valid grids are kept under kMostTexels, so that a run does not spend its time allocating gigabytes
// of lavapipe memory: the size limits themselves stay reachable (a width past maxImageDimension2D is
// never shrunk). The Toksvig single-pass pipeline takes about a second to compile on lavapipe, so a
// description the fuzzer makes valid on that path is created on the per-level path: both paths share
// the validation, which is what is fuzzed here.
// A VkFormat is any value of the enum's range, 0 .. 2^31 - 1 (VK_FORMAT_MAX_ENUM): a value past it is
// undefined behaviour in the caller before glint sees it (UBSan found the fuzzer making 0xffffffff).
// Input: a byte that picks the description, then its fields in declaration order.
#include <glint/headless.h>
#include <glint/reference/toksvig_mips.h>
#include <glint/specular_lut.h>
#include <glint/toksvig_mip_generator.h>
#include <glint/wave_sim.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "fuzz_input.h"

namespace {

constexpr uint64_t kMostTexels = uint64_t(1) << 18;

std::optional<glint::HeadlessDevice> g_device;

// Keeps a grid under kMostTexels without touching a side that is out of range on its own.
void limitArea(uint32_t& width, uint32_t& height, uint32_t maxSide) {
  if (width == 0 || height == 0 || width > maxSide || height > maxSide) return;
  if (uint64_t(width) * height > kMostTexels) height = uint32_t(std::max<uint64_t>(1, kMostTexels / width));
}

glint::ImageState takeImageState(glint::fuzz::FuzzInput& input) {
  glint::ImageState state;
  state.layout = VkImageLayout(input.takeUint32() % 16);  // the core layouts and the gaps between them
  if (input.takeBool()) state.layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  state.stages = VkPipelineStageFlags2(input.takeUint32());
  state.access = VkAccessFlags2(input.takeUint32());
  return state;
}

void checkRefusal(const glint::Status& status, const char* desc) {
  using glint::ErrorCode;
  const ErrorCode code = status.code();
  GLINT_FUZZ_CHECK(code == ErrorCode::invalidArgument || code == ErrorCode::unsupportedFormat ||
                       code == ErrorCode::missingFeature || code == ErrorCode::outOfMemory,
                   "%s refused with code %s: %s", desc, glint::toString(code), status.message().c_str());
  if (code != ErrorCode::outOfMemory)
    GLINT_FUZZ_CHECK(status.message().find(desc) != std::string::npos, "'%s' does not name %s",
                     status.message().c_str(), desc);
}

void fuzzWaveSim(glint::fuzz::FuzzInput& input, glint::Context& context, uint32_t maxSide) {
  glint::WaveSimDesc desc;
  desc.width = input.takeUint32();
  desc.height = input.takeUint32();
  limitArea(desc.width, desc.height, maxSide);
  desc.courantSquared = input.takeFloat();
  desc.cellSize = input.takeFloat();
  desc.waveSpeed = input.takeFloat();
  desc.dampingPerSecond = input.takeFloat();
  desc.stepRate = input.takeFloat();
  desc.maxStepsPerFrame = input.takeUint32();
  desc.raiseStepRateForStability = input.takeBool();
  glint::WaveBoundary* edges[] = {&desc.edges.xMin, &desc.edges.xMax, &desc.edges.yMin, &desc.edges.yMax};
  for (glint::WaveBoundary* edge : edges) *edge = glint::WaveBoundary(input.takeByte() % 7);
  desc.spongeWidth = input.takeUint32();
  desc.spongeStrength = input.takeFloat();
  desc.maxDropsPerFrame = input.takeUint32();
  desc.maxBodies = input.takeUint32();
  const VkFormat blendFormats[] = {VK_FORMAT_UNDEFINED, VK_FORMAT_R16_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                   VK_FORMAT_R32_SFLOAT, VK_FORMAT_R8G8B8A8_SRGB};
  desc.blendFormat = input.takeBool() ? VkFormat(input.takeUint32() & 0x7fffffffu) : input.pick(blendFormats);
  desc.publishedState = takeImageState(input);
  desc.framesInFlight = input.takeUint32();

  glint::Result<glint::WaveSim> sim = glint::WaveSim::create(context, desc);
  if (!sim) return checkRefusal(sim.status(), "WaveSimDesc");
  GLINT_FUZZ_CHECK(sim->surface().width == desc.width && sim->surface().height == desc.height, "surface %u x %u",
                   sim->surface().width, sim->surface().height);
  const float k = sim->courantSquared();
  // k = 0 is still water (WaveSimDesc.waveSpeed >= 0, so a speed whose k underflows is one too).
  GLINT_FUZZ_CHECK(k >= 0.0f && k <= glint::kMaxCourantSquared, "accepted with k = %g", double(k));
  const float d = sim->dampingPerStep();
  // d = 0 (a damping so strong that exp(-gamma dt) underflows) kills the velocity every step: frozen
  // water, stable, since the update h + d ((h - h_prev) + k lap h) then leaves h as it is.
  GLINT_FUZZ_CHECK(d >= 0.0f && d <= 1.0f, "accepted with a damping of %g per step", double(d));
  GLINT_FUZZ_CHECK(std::isfinite(sim->stepRate()) && sim->stepRate() > 0.0, "step rate %g", sim->stepRate());
  GLINT_FUZZ_CHECK((sim->blendTarget().image != VK_NULL_HANDLE) == (desc.blendFormat != VK_FORMAT_UNDEFINED),
                   "blend image against blendFormat %d", int(desc.blendFormat));
}

void fuzzSpecularLut(glint::fuzz::FuzzInput& input, glint::Context& context, uint32_t maxSide) {
  glint::SpecularLutDesc desc;
  const uint32_t layers = input.takeByte() % 9;  // 0 (refused) .. 8
  for (uint32_t i = 0; i < layers; ++i) desc.exponents.push_back(input.takeFloat());
  desc.width = input.takeUint32();
  desc.height = input.takeUint32();
  limitArea(desc.width, desc.height, maxSide);
  const VkFormat formats[] = {VK_FORMAT_R16_SFLOAT, VK_FORMAT_R32_SFLOAT, VK_FORMAT_R8_UNORM, VK_FORMAT_UNDEFINED};
  desc.format = input.takeBool() ? VkFormat(input.takeUint32() & 0x7fffffffu) : input.pick(formats);
  desc.layout = glint::SpecularLutLayout(input.takeByte() % 3);
  desc.finalState = takeImageState(input);

  glint::Result<glint::SpecularLutBaker> baker = glint::SpecularLutBaker::create(context, desc);
  if (!baker) return checkRefusal(baker.status(), "SpecularLutDesc");
  for (float s : desc.exponents) {
    GLINT_FUZZ_CHECK(std::isfinite(s) && s > 0.0f, "exponent %g accepted", double(s));
    GLINT_FUZZ_CHECK(desc.layout != glint::SpecularLutLayout::warped || s >= glint::kSpecularLutWarpedMinExponent,
                     "exponent %g accepted for the warped layout", double(s));
  }
  GLINT_FUZZ_CHECK(baker->image() != VK_NULL_HANDLE && baker->view() != VK_NULL_HANDLE, "no table");
}

void fuzzToksvig(glint::fuzz::FuzzInput& input, glint::Context& context, uint32_t maxSide) {
  glint::ToksvigMipGeneratorDesc desc;
  desc.width = input.takeUint32();
  desc.height = input.takeUint32();
  limitArea(desc.width, desc.height, maxSide);
  desc.decoding.encoding = glint::NormalEncoding(input.takeByte() % 8);
  desc.decoding.green = glint::GreenConvention(input.takeByte() % 3);
  desc.decoding.renormalize = input.takeBool();
  // Engine images need images of the engine's: the host source, and roughness none, constant or host.
  desc.source = glint::MipSource::host;
  desc.exponent = input.takeFloat();
  desc.roughness = glint::RoughnessSource(input.takeByte() % 3);
  desc.baseAlpha = input.takeFloat();
  desc.roughnessUnit = glint::RoughnessUnit(input.takeByte() % 3);
  desc.path = glint::MipPath(input.takeByte() % 3);
  desc.singlePassBlockSide = input.takeUint32();
  if (input.takeBool()) desc.singlePassBlockSide %= 20;

  // The same description on the per-level path, when the single pass would accept it (see the top).
  if (desc.path == glint::MipPath::singlePass) {
    glint::ToksvigMipGeneratorDesc perLevel = desc;
    perLevel.path = glint::MipPath::perLevel;
    const uint32_t side = desc.singlePassBlockSide;
    if (side == 0 || side == 4 || side == 8 || side == 16) desc = perLevel;
  }
  glint::Result<glint::ToksvigMipGenerator> generator = glint::ToksvigMipGenerator::create(context, desc);
  if (!generator) return checkRefusal(generator.status(), "ToksvigMipGeneratorDesc");
  GLINT_FUZZ_CHECK(generator->levelCount() == glint::reference::mipLevelCount(desc.width, desc.height),
                   "%u levels for %u x %u", generator->levelCount(), desc.width, desc.height);
  GLINT_FUZZ_CHECK(generator->normalMips().width == desc.width && generator->normalMips().height == desc.height,
                   "normal chain %u x %u", generator->normalMips().width, generator->normalMips().height);
  GLINT_FUZZ_CHECK((generator->toksvigFactorMips().image != VK_NULL_HANDLE) == (desc.exponent > 0.0f),
                   "factor chain against exponent %g", double(desc.exponent));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  glint::HeadlessDesc desc;  // no validation layer: glint must refuse bad descriptions by itself
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(desc);
  if (!device) {
    std::fprintf(stderr, "fuzz_descriptions: no device: %s\n", device.message().c_str());
    std::abort();
  }
  g_device.emplace(std::move(device).value());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  glint::fuzz::FuzzInput input(data, size);
  glint::Context& context = g_device->context();
  const uint32_t maxSide = g_device->properties().limits.maxImageDimension2D;
  switch (input.takeByte() % 3) {
    case 0: fuzzWaveSim(input, context, maxSide); break;
    case 1: fuzzSpecularLut(input, context, maxSide); break;
    default: fuzzToksvig(input, context, maxSide); break;
  }
  // lavapipe frees a destroyed pipeline only at the queue's next submission, and nothing else here
  // submits: without this one the pipelines of some 40,000 inputs (about 2 GB) stayed in the process,
  // and a fast machine reached libFuzzer's memory limit within the 20 s run.
  const glint::Status flushed = g_device->submit([](VkCommandBuffer) {});
  GLINT_FUZZ_CHECK(flushed.ok(), "empty submission: %s", flushed.message().c_str());
  return 0;
}
