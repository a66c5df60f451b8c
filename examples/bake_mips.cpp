// glint-bake mips IN --out OUT.exr: the Toksvig mip chain of a normal map (glint/toksvig_mip_generator.h),
// baked on the GPU (glint::HeadlessDevice; lavapipe by default) or with the CPU reference (--cpu).
//
// OUT.exr holds one subimage per level, largest first. Channels R, G, B: the average normal Na (not
// renormalized); A: 1 - |Na| (so |Na| = 1 - A; see glint/reference/toksvig_mips.h for why the shortening
// and not the length). With --exponent S two more channels, toksvig.ft and toksvig.fts: the Toksvig factor
// ft and the filtered exponent ft * S. With --roughness R.exr, R.exr gets the GGX alpha' chain in channel Y
// (alpha'^2 = alpha^2 + 2 sigma2, alpha = perceptual roughness squared), from --base-alpha or from
// --roughness-map.
#include <glint/headless.h>
#include <glint/io.h>
#include <glint/reference.h>
#include <glint/toksvig_mip_generator.h>

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bake_commands.h"
#include "bake_timestamps.h"
#include "tool_output.h"

namespace {

using namespace glint;

using MipsOptions = tools::BakeMipsOptions;
using bake::Failure;

struct Chains {
  std::vector<reference::MipLevel> normals, factor, alpha;
  std::string where;  // "the CPU reference" or the device's name
};

// Each step of the bake as it finishes (reading, baking, writing), so long work shows where it is.
void progress(const MipsOptions& options, const std::string& line) {
  if (!options.quiet) std::printf("glint-bake mips: %s\n", line.c_str());
  std::fflush(stdout);
}

std::optional<NormalEncoding> encodingFromName(const std::string& name) {
  static const std::map<std::string, NormalEncoding> names = {
      {"rgb8", NormalEncoding::rgb8Unorm},      {"rg8", NormalEncoding::rg8Unorm},
      {"rg16", NormalEncoding::rg16Unorm},      {"rgb16", NormalEncoding::rgba16Unorm},
      {"rgba16f", NormalEncoding::rgba16Float}, {"rgba32f", NormalEncoding::rgba32Float}};
  const auto found = names.find(name);
  if (found == names.end()) return std::nullopt;  // "auto"
  return found->second;
}

template <class T>
T orFail(Result<T>&& result) {
  if (!result) throw Failure{result.message()};
  return std::move(result).value();
}

void orFail(const Status& status) {
  if (!status) throw Failure{status.message()};
}

// The roughness values of the map's chosen channel, checked against the normal map's size.
std::vector<float> readRoughness(const MipsOptions& options, const io::NormalMapFile& normals) {
  io::FloatImage map = orFail(io::readImage(options.roughnessMap));
  if (map.width != normals.width || map.height != normals.height)
    throw Failure{"'" + options.roughnessMap + "' is " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                  ", the normal map is " + std::to_string(normals.width) + " x " + std::to_string(normals.height)};
  if (options.roughnessChannel >= map.channels)
    throw Failure{"--roughness-channel " + std::to_string(options.roughnessChannel) + ": '" + options.roughnessMap +
                  "' has " + std::to_string(map.channels) + " channel(s)"};
  std::vector<float> roughness(size_t(map.width) * map.height);
  for (size_t i = 0; i < roughness.size(); ++i) roughness[i] = map.pixels[i * map.channels + options.roughnessChannel];
  return roughness;
}

RoughnessUnit roughnessUnit(const MipsOptions& options) {
  return options.roughnessUnit == "alpha" ? RoughnessUnit::alpha : RoughnessUnit::perceptual;
}

// Every chain the options ask for, by the CPU reference: what the GPU generator records for them.
Chains referenceChains(const MipsOptions& options, const io::NormalMapFile& map, const NormalDecoding& decoding,
                       const std::vector<float>& roughness) {
  Chains chains;
  chains.where = "the CPU reference";
  chains.normals = orFail(reference::toksvigMipChain(map.pixels(), decoding));
  if (options.exponent > 0.0f) chains.factor = reference::toksvigFactorMaps(chains.normals, options.exponent);
  if (!roughness.empty()) {
    const auto alphaSquared = reference::boxMipChain(map.width, map.height, 1,
                                                     reference::alphaSquaredFromRoughness(roughness, roughnessUnit(options)));
    chains.alpha = reference::ggxAlphaMaps(chains.normals, alphaSquared);
  } else if (!options.roughnessOutput.empty()) {
    chains.alpha = reference::ggxAlphaMaps(chains.normals, options.baseRoughness);
  }
  return chains;
}

Chains bakeOnCpu(const MipsOptions& options, const io::NormalMapFile& map, const NormalDecoding& decoding,
                 const std::vector<float>& roughness) {
  Chains chains = referenceChains(options, map, decoding, roughness);
  progress(options, std::to_string(chains.normals.size()) + " levels baked on " + chains.where);
  return chains;
}

// Every level of an fp16 output chain, as floats.
std::vector<reference::MipLevel> readChain(HeadlessDevice& device, const MipChainImage& chain, uint32_t channels) {
  std::vector<reference::MipLevel> levels;
  for (uint32_t level = 0; level < chain.mipLevels; ++level) {
    ImageRegion region;
    region.image = chain.image;
    region.format = chain.format;
    region.width = reference::mipSize(chain.width, level);
    region.height = reference::mipSize(chain.height, level);
    region.mipLevel = level;
    region.state = kTransferSource;
    levels.push_back({region.width, region.height, channels, orFail(device.readImageFloats(region))});
  }
  return levels;
}

// GPU timestamps around `runs` records of the chain (the texels uploaded once before), and the CPU
// reference on the same input, medians printed side by side.
void timeChain(const MipsOptions& options, HeadlessDevice& device, ToksvigMipGenerator& generator,
               const io::NormalMapFile& map, const NormalDecoding& decoding, const std::vector<float>& roughness) {
  const bake::Timestamps timestamps(device, 2);
  if (!timestamps.available()) throw Failure{"--time: " + timestamps.whyUnavailable()};

  std::vector<double> gpuMs, cpuMs;
  for (uint32_t run = 0; run < options.timeRuns; ++run) {
    Status recorded;
    const Status submitted = device.submit([&](VkCommandBuffer cmd) {
      timestamps.reset(cmd);
      timestamps.mark(cmd, 0);
      ToksvigMipRecordDesc record;  // no texels: the ones uploaded for the bake
      record.outputsAfter = kTransferSource;
      recorded = generator.record(cmd, record);
      timestamps.mark(cmd, 1);
    });
    orFail(recorded);
    orFail(submitted);
    const double ms = timestamps.milliseconds(0);
    if (ms < 0) throw Failure{"--time: vkGetQueryPoolResults failed"};
    gpuMs.push_back(ms);
    const auto start = std::chrono::steady_clock::now();
    referenceChains(options, map, decoding, roughness);  // the same chains as the generator's record
    cpuMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  const char* threads = std::getenv("LP_NUM_THREADS");
  std::printf("glint-bake mips: chain of %u x %u %s, median of %u runs: GPU %.2f ms (%s%s%s), CPU reference %.2f ms\n",
              map.width, map.height, toString(map.encoding), options.timeRuns, tools::median(gpuMs), device.deviceName().c_str(),
              threads != nullptr ? ", LP_NUM_THREADS=" : "", threads != nullptr ? threads : "", tools::median(cpuMs));
}

Chains bakeOnGpu(const MipsOptions& options, const io::NormalMapFile& map, const NormalDecoding& decoding,
                 const std::vector<float>& roughness) {
  HeadlessDesc deviceDesc;
  deviceDesc.device = options.device;
  deviceDesc.validation = options.validate;
  deviceDesc.graphics = false;
  HeadlessDevice device = orFail(HeadlessDevice::create(deviceDesc));

  ToksvigMipGeneratorDesc desc;
  desc.width = map.width;
  desc.height = map.height;
  desc.decoding = decoding;
  desc.exponent = options.exponent;
  desc.path = options.path == "per-level" ? MipPath::perLevel : MipPath::singlePass;
  if (!roughness.empty()) {
    desc.roughness = RoughnessSource::host;
    desc.roughnessUnit = roughnessUnit(options);
  } else if (!options.roughnessOutput.empty()) {
    desc.roughness = RoughnessSource::constant;
    desc.baseAlpha = options.baseRoughness;
  }
  ToksvigMipGenerator generator = orFail(ToksvigMipGenerator::create(device.context(), desc));
  Status recorded;
  const Status submitted = device.submit([&](VkCommandBuffer cmd) {
    ToksvigMipRecordDesc record;
    record.hostPixels = map.bytes;
    record.hostRoughness = roughness;
    record.outputsAfter = kTransferSource;
    recorded = generator.record(cmd, record);
  });
  orFail(recorded);
  orFail(submitted);

  Chains chains;
  chains.where = device.deviceName();
  chains.normals = readChain(device, generator.normalMips(), 4);
  if (options.exponent > 0.0f) chains.factor = readChain(device, generator.toksvigFactorMips(), 2);
  if (desc.roughness != RoughnessSource::none) chains.alpha = readChain(device, generator.ggxAlphaMips(), 1);
  progress(options, std::to_string(chains.normals.size()) + " levels baked on " + chains.where);
  if (options.timeRuns > 0) timeChain(options, device, generator, map, decoding, roughness);
  if (const uint32_t messages = device.validationMessageCount(); messages > 0)
    throw Failure{std::to_string(messages) + " validation message(s), the last: " + device.lastValidationMessage()};
  return chains;
}

std::vector<io::FloatImage> toImages(const Chains& chains) {
  std::vector<io::FloatImage> images;
  for (size_t level = 0; level < chains.normals.size(); ++level) {
    const reference::MipLevel& normals = chains.normals[level];
    const bool factor = !chains.factor.empty();
    const uint32_t channels = factor ? 6 : 4;
    io::FloatImage image{normals.width, normals.height, channels, std::vector<float>(size_t(normals.width) * normals.height * channels)};
    for (size_t i = 0; i < size_t(normals.width) * normals.height; ++i) {
      for (uint32_t c = 0; c < 4; ++c) image.pixels[i * channels + c] = normals.texels[i * 4 + c];
      if (factor)
        for (uint32_t c = 0; c < 2; ++c) image.pixels[i * channels + 4 + c] = chains.factor[level].texels[i * 2 + c];
    }
    images.push_back(std::move(image));
  }
  return images;
}

}  // namespace

namespace glint::bake {

void runMips(const MipsOptions& options) {
  NormalDecoding decoding;
  const io::NormalMapFile map = orFail(io::readNormalMap(options.input, encodingFromName(options.encoding)));
  decoding.encoding = map.encoding;
  decoding.green = options.green == "directx" ? GreenConvention::directX : GreenConvention::openGL;
  decoding.renormalize = !options.noRenormalize;
  progress(options, "'" + options.input + "': " + std::to_string(map.width) + " x " + std::to_string(map.height) +
                        ", " + std::to_string(map.fileChannels) + "-channel " + map.fileType + ", read as " +
                        toString(map.encoding));
  const std::vector<float> roughness = options.roughnessMap.empty() ? std::vector<float>{} : readRoughness(options, map);

  const Chains chains = options.cpu ? bakeOnCpu(options, map, decoding, roughness) : bakeOnGpu(options, map, decoding, roughness);

  std::vector<std::string> names = {"R", "G", "B", "A"};
  if (!chains.factor.empty()) {
    names.push_back("toksvig.ft");
    names.push_back("toksvig.fts");
  }
  orFail(io::writeSubimages(options.output, toImages(chains), names));
  progress(options, "wrote '" + options.output + "'");
  if (!chains.alpha.empty()) {
    std::vector<io::FloatImage> alpha;
    for (const reference::MipLevel& level : chains.alpha) alpha.push_back({level.width, level.height, 1, level.texels});
    orFail(io::writeSubimages(options.roughnessOutput, alpha));
    progress(options, "wrote '" + options.roughnessOutput + "' (GGX alpha' in Y)");
  }
}

}  // namespace glint::bake
