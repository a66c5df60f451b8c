// glint-toksvig-compare: how much of the specular error of renormalized normal-map mips Toksvig removes,
// measured against the ground truth (below), through float64 formulas and through glint's own path.
//
// Ground truth of a mip texel: the mean of max(0, N_i . H)^s over the base texels of its footprint
// (glint/reference/toksvig_mips.h, mipFootprint), the base renormalized. Compared, per level and exponent,
// as RMSE over every texel and 13 half vectors (0, 15 and 30 degrees off the macro normal +z):
// - naive: the renormalized mip, max(0, normalize(Na) . H)^s (Na in float64);
// - analytic f64: ft * (max(0, Na . H) / |Na|)^(ft s), Na in float64;
// - library: ToksvigMipGenerator's chain read back from the GPU (fp16, r = 1 - alpha channel) and
//   SpecularLutBaker's R16F warped table read back and looked up with reference::lookup (the sampler
//   emulated), at (Na . H, r^2): what an engine's shader gets from specular_lut.glsl;
// - GGX: the same question for a GGX lobe. alpha = sqrt(2 / (s + 2)) (glint/toksvig.h), the ground truth
//   is the mean over the footprint of D(N_i . H; alpha), the naive value D(normalize(Na) . H; alpha), the
//   Toksvig value D(Na . H / |Na|; alpha') with alpha' from the GPU's ggxAlphaMips (constant base alpha).
//   D is the normalized GGX distribution, divided by its peak D(1; alpha) = 1 / (pi alpha^2) so that the
//   numbers are on the same scale as the Blinn-Phong ones.
// gain = 1 - rmse(Toksvig) / rmse(naive). --max-gain-loss fails the run (exit 3) when the library's gain
// is more than that below the float64 analytic gain at some level and exponent.
#include <glint/headless.h>
#include <glint/io.h>
#include <glint/reference.h>
#include <glint/specular_lut.h>
#include <glint/toksvig.h>
#include <glint/toksvig_mip_generator.h>

#include "glint_toksvig_compare_options.h"
#include "tool_output.h"
#include <glint_shaders/toksvig_compare_render_comp.spv.h>
#include <water/gpu_objects.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <random>
#include <string>
#include <vector>

namespace {

[[noreturn]] void fail(const std::string& message, int code = 1) {
  std::fprintf(stderr, "glint-toksvig-compare: %s\n", message.c_str());
  std::exit(code);
}


using Options = glint::tools::ToksvigCompareOptions;

// The render shader's push constants (toksvig_compare_render.comp).
struct RenderPush {
  int32_t panelWidth, panelHeight, gtSide, lutLayer;
  float exponent, tilesPerUnit, cameraHeight, pitch, tanHalfFov, sunElevation, sunAzimuth, exposure;
};
static_assert(sizeof(RenderPush) == 48);

constexpr std::array<float, 3> kExponents = {16.0f, 40.0f, 128.0f};

struct Vec3 {
  double x = 0, y = 0, z = 0;
};
double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

std::vector<Vec3> halfVectors() {
  std::vector<Vec3> h;
  h.push_back({0, 0, 1});
  for (double theta : {15.0, 30.0})
    for (int k = 0; k < 6; ++k) {
      const double t = theta * M_PI / 180.0, p = (k + (theta > 20 ? 0.5 : 0.0)) * M_PI / 3.0;
      h.push_back({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    }
  return h;
}

// Band-limited noise height field -> normals: a sum of random waves up to a few texels long, tileable.
std::vector<float> syntheticNormals(uint32_t size) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> dx(size_t(size) * size), dy(size_t(size) * size);
  for (int wave = 0; wave < 48; ++wave) {
    const int kx = int(u(rng) * 40) - 20, ky = int(u(rng) * 40) - 20;
    const double phase = u(rng) * 2 * M_PI, amp = 0.6 / std::sqrt(1.0 + kx * kx + ky * ky);
    for (uint32_t y = 0; y < size; ++y)
      for (uint32_t x = 0; x < size; ++x) {
        const double a = 2 * M_PI * (kx * double(x) + ky * double(y)) / size + phase;
        dx[size_t(y) * size + x] += amp * kx * std::cos(a) * 2 * M_PI / size * 4;
        dy[size_t(y) * size + x] += amp * ky * std::cos(a) * 2 * M_PI / size * 4;
      }
  }
  std::vector<float> rgba(size_t(size) * size * 4);
  for (size_t i = 0; i < dx.size(); ++i) {
    const double l = std::sqrt(dx[i] * dx[i] + dy[i] * dy[i] + 1);
    rgba[4 * i + 0] = float(-dx[i] / l);
    rgba[4 * i + 1] = float(-dy[i] / l);
    rgba[4 * i + 2] = float(1 / l);
    rgba[4 * i + 3] = 1;
  }
  return rgba;
}

// Summed-area table in double, for footprint means of any per-texel quantity.
struct Sat {
  uint32_t w = 0, h = 0;
  std::vector<double> s;
  Sat(uint32_t width, uint32_t height, const std::vector<double>& v) : w(width), h(height), s(size_t(w + 1) * (h + 1)) {
    for (uint32_t y = 0; y < h; ++y) {
      double row = 0;
      for (uint32_t x = 0; x < w; ++x) {
        row += v[size_t(y) * w + x];
        s[size_t(y + 1) * (w + 1) + x + 1] = s[size_t(y) * (w + 1) + x + 1] + row;
      }
    }
  }
  double mean(const glint::reference::Footprint& f) const {
    auto at = [&](uint32_t x, uint32_t y) { return s[size_t(y) * (w + 1) + x]; };
    const double sum = at(f.x1, f.y1) - at(f.x0, f.y1) - at(f.x1, f.y0) + at(f.x0, f.y0);
    return sum / (double(f.x1 - f.x0) * double(f.y1 - f.y0));
  }
};

// GGX D(c; a) / D(1; alpha), the distribution of roughness a relative to the peak of base roughness alpha:
// D(c; a) = a^2 / (pi d^2), D(1; alpha) = 1 / (pi alpha^2), so the ratio is a^2 alpha^2 / d^2.
double ggxRatio(double c, double a2, double alpha2) {
  if (c <= 0) return 0;
  const double d = c * c * (a2 - 1) + 1;
  return a2 * alpha2 / (d * d);
}

struct Row {
  uint32_t level = 0;
  float s = 0;
  double naive = 0, analytic = 0, library = 0, libraryDotN = 0, ggxNaive = 0, ggxToksvig = 0;
  double gain(double v) const { return 1.0 - v / naive; }
};

std::vector<float> readFloats(glint::HeadlessDevice& device, const glint::ImageRegion& region) {
  glint::Result<std::vector<float>> values = device.readImageFloats(region);
  if (!values) fail(values.message());
  return std::move(values).value();
}

void check(VkResult result, const char* what) {
  if (result != VK_SUCCESS) fail(std::string(what) + " failed: VkResult " + std::to_string(result));
}

void imageBarrier(VkCommandBuffer cmd, VkImage image, const glint::ImageState& from, const glint::ImageState& to,
                  uint32_t layerCount = 1) {
  pond::imageBarrier(cmd, image, VK_IMAGE_ASPECT_COLOR_BIT, from.layout, to.layout, from.stages, from.access, to.stages,
                     to.access, layerCount);
}

// The before/after image (read the shader's header): four panels, written as one PNG. Prints each panel's
// RMSE against the ground-truth panel (the luma of the 8-bit values, every pixel of the panel).
void renderImage(const Options& options, glint::HeadlessDevice& device, glint::ToksvigMipGenerator& generator,
                 const glint::SpecularLutBaker& lut, uint32_t lutLayer) {
  const VkDevice vkDevice = device.device();
  pond::GpuObjects objects(device.physicalDevice(), vkDevice);
  const uint32_t width = 4 * options.panelWidth, height = options.panelHeight;
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(device.physicalDevice(), &properties);
  if (width > properties.limits.maxImageDimension2D || height > properties.limits.maxImageDimension2D)
    fail("--panel-width " + std::to_string(options.panelWidth) + ", --panel-height " + std::to_string(height) +
         ": the image would be " + std::to_string(width) + " x " + std::to_string(height) + ", beyond the device's " +
         "maxImageDimension2D of " + std::to_string(properties.limits.maxImageDimension2D));
  pond::GpuImage target = objects.createImage(VK_FORMAT_R8G8B8A8_UNORM, {width, height},
                                              VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  VkSamplerCreateInfo samplerInfo{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  samplerInfo.magFilter = VK_FILTER_LINEAR;
  samplerInfo.minFilter = VK_FILTER_LINEAR;
  samplerInfo.mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  samplerInfo.addressModeU = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  samplerInfo.addressModeV = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  samplerInfo.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  samplerInfo.maxLod = VK_LOD_CLAMP_NONE;
  VkSampler sampler = VK_NULL_HANDLE;
  check(vkCreateSampler(vkDevice, &samplerInfo, nullptr, &sampler), "vkCreateSampler");

  std::array<VkDescriptorSetLayoutBinding, 3> bindings{};
  for (uint32_t i = 0; i < 3; ++i) {
    bindings[i].binding = i;
    bindings[i].descriptorType = i < 2 ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    bindings[i].descriptorCount = 1;
    bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
  }
  VkDescriptorSetLayoutCreateInfo setLayoutInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setLayoutInfo.bindingCount = uint32_t(bindings.size());
  setLayoutInfo.pBindings = bindings.data();
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  check(vkCreateDescriptorSetLayout(vkDevice, &setLayoutInfo, nullptr, &setLayout), "vkCreateDescriptorSetLayout");
  VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(RenderPush)};
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  layoutInfo.pushConstantRangeCount = 1;
  layoutInfo.pPushConstantRanges = &range;
  VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
  check(vkCreatePipelineLayout(vkDevice, &layoutInfo, nullptr, &pipelineLayout), "vkCreatePipelineLayout");
  VkPipeline pipeline = objects.createComputePipeline(glint::spirv::toksvig_compare_render_comp, pipelineLayout);
  std::array<VkDescriptorPoolSize, 2> poolSizes{
      {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2}, {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1}}};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = 1;
  poolInfo.poolSizeCount = uint32_t(poolSizes.size());
  poolInfo.pPoolSizes = poolSizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vkCreateDescriptorPool(vkDevice, &poolInfo, nullptr, &pool), "vkCreateDescriptorPool");
  VkDescriptorSetAllocateInfo allocInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  allocInfo.descriptorPool = pool;
  allocInfo.descriptorSetCount = 1;
  allocInfo.pSetLayouts = &setLayout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  check(vkAllocateDescriptorSets(vkDevice, &allocInfo, &set), "vkAllocateDescriptorSets");
  const VkDescriptorImageInfo mipsInfo{sampler, generator.normalMips().view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  VkDescriptorImageInfo lutInfo = lut.descriptorImageInfo();
  lutInfo.imageLayout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
  const VkDescriptorImageInfo targetInfo{VK_NULL_HANDLE, target.view, VK_IMAGE_LAYOUT_GENERAL};
  std::array<VkWriteDescriptorSet, 3> writes{};
  const VkDescriptorImageInfo* infos[3] = {&mipsInfo, &lutInfo, &targetInfo};
  for (uint32_t i = 0; i < 3; ++i) {
    writes[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
    writes[i].dstSet = set;
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = bindings[i].descriptorType;
    writes[i].pImageInfo = infos[i];
  }
  vkUpdateDescriptorSets(vkDevice, uint32_t(writes.size()), writes.data(), 0, nullptr);

  RenderPush push{};
  push.panelWidth = int32_t(options.panelWidth);
  push.panelHeight = int32_t(options.panelHeight);
  push.gtSide = int32_t(options.gtSide);
  push.lutLayer = int32_t(lutLayer);
  push.exponent = options.imageExponent;
  push.tilesPerUnit = options.tilesPerUnit;
  push.cameraHeight = 1.0f;
  push.pitch = float(-9.5 * M_PI / 180.0);
  push.tanHalfFov = float(std::tan(10.0 * M_PI / 180.0));
  push.sunElevation = float(6.0 * M_PI / 180.0);
  push.sunAzimuth = 0.0f;
  push.exposure = 1.5f;
  std::printf("rendering %u x %u (4 panels), ground truth %u samples a pixel ...\n", width, height,
              options.gtSide * options.gtSide);
  std::fflush(stdout);
  glint::Status recorded;
  const glint::ImageState undefined{VK_IMAGE_LAYOUT_UNDEFINED, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE};
  const glint::ImageState storageWrite{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                       VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
  glint::Status submitted = device.submit([&](VkCommandBuffer cmd) {
    glint::ToksvigMipRecordDesc record;  // the texels uploaded for the numbers are reused
    record.outputsAfter = glint::kSampledByCompute;
    recorded = generator.record(cmd, record);
    imageBarrier(cmd, lut.image(), lut.desc().finalState, glint::kSampledByCompute, lut.layerCount());
    imageBarrier(cmd, target.image, undefined, storageWrite);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelineLayout, 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cmd, pipelineLayout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
    imageBarrier(cmd, target.image, storageWrite, glint::kTransferSource);
    imageBarrier(cmd, lut.image(), glint::kSampledByCompute, lut.desc().finalState, lut.layerCount());
  });
  if (!recorded) fail(recorded.message());
  if (!submitted) fail(submitted.message());
  glint::ImageRegion region;
  region.image = target.image;
  region.format = VK_FORMAT_R8G8B8A8_UNORM;
  region.width = width;
  region.height = height;
  region.state = glint::kTransferSource;
  const std::vector<float> rgba = readFloats(device, region);
  glint::io::FloatImage image{width, height, 3, std::vector<float>(size_t(width) * height * 3)};
  for (size_t i = 0; i < size_t(width) * height; ++i)
    for (int c = 0; c < 3; ++c) image.pixels[3 * i + c] = rgba[4 * i + c];
  // Image-space error of each panel against the ground-truth panel (luma of the 8-bit values).
  const char* names[3] = {"renormalized mips", "Toksvig LUT", "Toksvig analytic"};
  for (uint32_t panel = 0; panel < 3; ++panel) {
    double sum = 0, mean = 0, meanTruth = 0;
    size_t n = 0;
    for (uint32_t y = 0; y < height; ++y)
      for (uint32_t x = 0; x < options.panelWidth; ++x) {
        double a = 0, b = 0;
        for (int c = 0; c < 3; ++c) {
          a += image.at(panel * options.panelWidth + x, y, c) / 3;
          b += image.at(3 * options.panelWidth + x, y, c) / 3;
        }
        sum += (a - b) * (a - b);
        mean += a;
        meanTruth += b;
        ++n;
      }
    std::printf("image panel %-18s RMSE against ground truth %.4f, mean %.4f (ground truth %.4f)\n", names[panel],
                std::sqrt(sum / n), mean / n, meanTruth / n);
  }
  glint::Status written = glint::io::writeImage(options.png, image);
  if (!written) fail(written.message());
  std::printf("wrote %s (panels: renormalized mips | Toksvig LUT | Toksvig analytic | ground truth)\n",
              options.png.c_str());
  if (device.validationMessageCount() > 0) fail("validation: " + device.lastValidationMessage());
  vkDestroyDescriptorPool(vkDevice, pool, nullptr);
  vkDestroyPipeline(vkDevice, pipeline, nullptr);
  vkDestroyPipelineLayout(vkDevice, pipelineLayout, nullptr);
  vkDestroyDescriptorSetLayout(vkDevice, setLayout, nullptr);
  vkDestroySampler(vkDevice, sampler, nullptr);
  objects.destroy(target);
}

int run(const Options& options) {
  // The map as decoded floats (rgba32Float encoding: x, y, z as they are), decoded like an 8-bit map would be.
  uint32_t width = 0, height = 0;
  std::vector<float> rgba;
  std::string name;
  if (options.synthetic > 0) {
    width = height = options.synthetic;
    rgba = syntheticNormals(options.synthetic);
    name = "synthetic " + std::to_string(width);
  } else {
    glint::Result<glint::io::FloatImage> image = glint::io::readImage(options.map);
    if (!image) fail(image.message());
    if (image->channels < 2) fail(options.map + ": needs at least 2 channels, has " + std::to_string(image->channels));
    width = options.crop > 0 ? std::min(options.crop, image->width) : image->width;
    height = options.crop > 0 ? std::min(options.crop, image->height) : image->height;
    rgba.resize(size_t(width) * height * 4);
    for (size_t i = 0; i < size_t(width) * height; ++i) {
      const float* p = &image->pixels[((i / width) * image->width + i % width) * image->channels];
      const float x = 2 * p[0] - 1, y = 2 * p[1] - 1;
      const float z = image->channels >= 3 ? 2 * p[2] - 1 : std::sqrt(std::max(0.0f, 1 - x * x - y * y));
      rgba[4 * i + 0] = x;
      rgba[4 * i + 1] = options.directX ? -y : y;
      rgba[4 * i + 2] = z;
      rgba[4 * i + 3] = 1;
    }
    name = options.map;
  }
  glint::NormalDecoding decoding;
  decoding.encoding = glint::NormalEncoding::rgba32Float;
  decoding.renormalize = true;
  const std::span<const std::byte> bytes = std::as_bytes(std::span<const float>(rgba));
  glint::NormalMapPixels pixels{width, height, bytes};
  glint::Result<std::vector<float>> decoded = glint::reference::decodeNormalMap(pixels, decoding);
  if (!decoded) fail(decoded.message());
  const size_t baseCount = size_t(width) * height;
  std::vector<Vec3> base(baseCount);
  for (size_t i = 0; i < baseCount; ++i) {
    // Renormalized again in double: the ground truth's unit base normals.
    Vec3 n{(*decoded)[3 * i], (*decoded)[3 * i + 1], (*decoded)[3 * i + 2]};
    const double l = std::sqrt(dot(n, n));
    base[i] = l > 0 ? Vec3{n.x / l, n.y / l, n.z / l} : Vec3{};
  }
  const uint32_t levels = glint::reference::mipLevelCount(width, height);
  std::printf("map: %s, %u x %u, %u levels\n", name.c_str(), width, height, levels);
  std::fflush(stdout);

  // The library's path on the GPU: one generator per exponent (each with its GGX chain at alpha(s)), the LUT.
  glint::HeadlessDesc headlessDesc;
  headlessDesc.device = options.device;
  headlessDesc.validation = options.validation;
  headlessDesc.graphics = false;
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(headlessDesc);
  if (!device) fail(device.message());
  std::vector<glint::ToksvigMipGenerator> generators;
  for (float s : kExponents) {
    glint::ToksvigMipGeneratorDesc desc;
    desc.width = width;
    desc.height = height;
    desc.decoding = decoding;
    desc.exponent = s;
    desc.roughness = glint::RoughnessSource::constant;
    desc.baseAlpha = glint::toksvig::alphaFromExponent(s);
    glint::Result<glint::ToksvigMipGenerator> generator = glint::ToksvigMipGenerator::create(device->context(), desc);
    if (!generator) fail(generator.message());
    generators.push_back(std::move(generator.value()));
  }
  glint::SpecularLutDesc lutDesc;
  lutDesc.exponents.assign(kExponents.begin(), kExponents.end());
  lutDesc.finalState = glint::kTransferSource;
  glint::Result<glint::SpecularLutBaker> lut = glint::SpecularLutBaker::create(device->context(), lutDesc);
  if (!lut) fail(lut.message());
  glint::Status recorded;
  glint::Status submitted = device->submit([&](VkCommandBuffer cmd) {
    lut->record(cmd);
    for (glint::ToksvigMipGenerator& generator : generators) {
      glint::ToksvigMipRecordDesc record;
      record.hostPixels = bytes;
      record.outputsAfter = glint::kTransferSource;
      if (recorded) recorded = generator.record(cmd, record);
    }
  });
  if (!recorded) fail(recorded.message());
  if (!submitted) fail(submitted.message());

  std::vector<std::vector<float>> lutTexels;
  for (uint32_t layer = 0; layer < kExponents.size(); ++layer) {
    glint::ImageRegion region;
    region.image = lut->image();
    region.format = lutDesc.format;
    region.width = lutDesc.width;
    region.height = lutDesc.height;
    region.arrayLayer = layer;
    region.state = lutDesc.finalState;
    lutTexels.push_back(readFloats(*device, region));
  }
  // gpuChain[level]: 4 floats a texel; gpuAlpha[exponent][level]: 1 float.
  std::vector<std::vector<float>> gpuChain(levels);
  std::vector<std::vector<std::vector<float>>> gpuAlpha(kExponents.size(), std::vector<std::vector<float>>(levels));
  for (uint32_t level = 0; level < levels; ++level) {
    const uint32_t w = glint::reference::mipSize(width, level), h = glint::reference::mipSize(height, level);
    glint::ImageRegion region;
    region.width = w;
    region.height = h;
    region.mipLevel = level;
    region.state = generators[0].outputState();
    region.image = generators[0].normalMips().image;
    region.format = generators[0].normalMips().format;
    gpuChain[level] = readFloats(*device, region);
    for (size_t e = 0; e < kExponents.size(); ++e) {
      region.image = generators[e].ggxAlphaMips().image;
      region.format = generators[e].ggxAlphaMips().format;
      gpuAlpha[e][level] = readFloats(*device, region);
    }
  }
  if (device->validationMessageCount() > 0) fail("validation: " + device->lastValidationMessage());

  // Footprint means of the base normals, in double.
  std::vector<double> channel(baseCount);
  std::vector<Sat> normalSat;
  for (int c = 0; c < 3; ++c) {
    for (size_t i = 0; i < baseCount; ++i) channel[i] = c == 0 ? base[i].x : c == 1 ? base[i].y : base[i].z;
    normalSat.emplace_back(width, height, channel);
  }

  const std::vector<Vec3> hs = halfVectors();
  std::vector<Row> rows;
  for (uint32_t level = options.minLevel; level < levels; ++level)
    for (float s : kExponents) rows.push_back({level, s});
  auto rowOf = [&](uint32_t level, size_t e) -> Row& { return rows[(level - options.minLevel) * kExponents.size() + e]; };
  std::vector<size_t> samples(levels);

  for (size_t e = 0; e < kExponents.size(); ++e) {
    const double s = kExponents[e];
    const double alpha2 = 2.0 / (s + 2.0);
    std::printf("exponent %g ...\n", s);
    std::fflush(stdout);
    for (const Vec3& H : hs) {
      for (size_t i = 0; i < baseCount; ++i) channel[i] = std::pow(std::max(0.0, dot(base[i], H)), s);
      const Sat truth(width, height, channel);
      for (size_t i = 0; i < baseCount; ++i) channel[i] = ggxRatio(dot(base[i], H), alpha2, alpha2);
      const Sat ggxTruth(width, height, channel);
      for (uint32_t level = options.minLevel; level < levels; ++level) {
        Row& row = rowOf(level, e);
        const uint32_t w = glint::reference::mipSize(width, level), h = glint::reference::mipSize(height, level);
        for (uint32_t y = 0; y < h; ++y)
          for (uint32_t x = 0; x < w; ++x) {
            const glint::reference::Footprint f = glint::reference::mipFootprint(width, height, level, x, y);
            const Vec3 na{normalSat[0].mean(f), normalSat[1].mean(f), normalSat[2].mean(f)};
            const double r = std::sqrt(dot(na, na));
            const double nh = dot(na, H);
            const double gt = truth.mean(f);
            const double cosine = r > 0 ? std::max(0.0, nh) / r : 0.0;
            const double naive = std::pow(cosine, s);
            const double ft = r / (r + s * (1 - r));
            const double analytic = r > 0 ? ft * std::pow(cosine, ft * s) : 0.0;
            // As a shader takes them from the texel (glint/toksvig.h): r, and Na at that length.
            const float* t = &gpuChain[level][(size_t(y) * w + x) * 4];
            const float gr = glint::toksvig::lengthFromMip(t[0], t[1], t[2], t[3]);
            const glint::toksvig::MipNormal gn = glint::toksvig::normalFromMip(t[0], t[1], t[2], t[3]);
            const float gnh = float(gn.x * H.x + gn.y * H.y + gn.z * H.z);
            const float library = glint::reference::lookup(glint::SpecularLutLayout::warped, lutTexels[e], lutDesc.width,
                                                           lutDesc.height, float(s), gnh, gr * gr);
            const float libraryDotN =
                glint::reference::lookup(glint::SpecularLutLayout::warped, lutTexels[e], lutDesc.width, lutDesc.height,
                                         float(s), gnh, t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            const double ggt = ggxTruth.mean(f);
            const double ggxNaive = ggxRatio(cosine, alpha2, alpha2);
            const double a = gpuAlpha[e][level][size_t(y) * w + x];
            const double ggxToksvig = ggxRatio(gr > 0 ? std::min(1.0, std::max(0.0, double(gnh)) / gr) : 0.0, a * a, alpha2);
            row.naive += (naive - gt) * (naive - gt);
            row.analytic += (analytic - gt) * (analytic - gt);
            row.library += (library - gt) * (library - gt);
            row.libraryDotN += (libraryDotN - gt) * (libraryDotN - gt);
            row.ggxNaive += (ggxNaive - ggt) * (ggxNaive - ggt);
            row.ggxToksvig += (ggxToksvig - ggt) * (ggxToksvig - ggt);
          }
        if (e == 0 && &H == &hs.front()) samples[level] = size_t(w) * h * hs.size();
      }
    }
  }
  for (Row& row : rows) {
    const double n = double(samples[row.level]);
    for (double* v : {&row.naive, &row.analytic, &row.library, &row.libraryDotN, &row.ggxNaive, &row.ggxToksvig})
      *v = std::sqrt(*v / n);
  }

  std::printf("\nRMSE against the footprint mean (13 half vectors up to 30 deg), gain = 1 - rmse/rmse(naive)\n");
  std::printf("%5s %5s | %8s %8s %6s | %8s %6s | %8s %6s | %8s %8s %6s\n", "level", "s", "naive", "f64", "gain",
              "library", "gain", "lib N.N", "gain", "GGX nv", "GGX tk", "gain");
  double worstLoss = -1;
  const Row* worst = nullptr;
  for (const Row& row : rows) {
    std::printf("%5u %5g | %8.5f %8.5f %5.1f%% | %8.5f %5.1f%% | %8.5f %5.1f%% | %8.5f %8.5f %5.1f%%\n", row.level,
                row.s, row.naive, row.analytic, 100 * row.gain(row.analytic), row.library, 100 * row.gain(row.library),
                row.libraryDotN, 100 * row.gain(row.libraryDotN), row.ggxNaive, row.ggxToksvig,
                100 * (1 - row.ggxToksvig / row.ggxNaive));
    // A level whose naive error is ~0 (a flat map) has no gain to keep.
    if (row.naive < 1e-4) continue;
    const double loss = row.gain(row.analytic) - row.gain(row.library);
    if (loss > worstLoss) {
      worstLoss = loss;
      worst = &row;
    }
  }
  if (worst)
    std::printf("largest gain lost by the library path: %.2f percentage points (level %u, s = %g)\n", 100 * worstLoss,
                worst->level, worst->s);

  if (!options.json.empty()) {
    std::string out;
    glint::tools::appendf(out, "{\n  \"map\": %s,\n  \"width\": %u,\n  \"height\": %u,\n  \"half_vectors\": %zu,\n  \"rows\": [\n",
                          glint::tools::jsonString(name).c_str(), width, height, hs.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      glint::tools::appendf(out,
          "    {\"level\": %u, \"exponent\": %g, \"naive\": %.7g, \"analytic_f64\": %.7g, \"library\": %.7g, "
          "\"library_dot_n\": %.7g, \"ggx_naive\": %.7g, \"ggx_toksvig\": %.7g, \"gain_analytic\": %.5f, "
          "\"gain_library\": %.5f, \"gain_ggx\": %.5f}%s\n",
          r.level, r.s, r.naive, r.analytic, r.library, r.libraryDotN, r.ggxNaive, r.ggxToksvig,
          r.gain(r.analytic), r.gain(r.library), 1 - r.ggxToksvig / r.ggxNaive, i + 1 < rows.size() ? "," : "");
    }
    out += "  ]\n}\n";
    if (const std::string problem = glint::tools::writeTextFile(options.json, out); !problem.empty())
      fail("--json: " + problem);
    std::printf("wrote %s\n", options.json.c_str());
  }
  if (!options.png.empty()) {
    size_t e = 0;
    while (e < kExponents.size() && kExponents[e] != options.imageExponent) ++e;
    renderImage(options, *device, generators[e], *lut, uint32_t(e));
  }
  if (options.minGain >= 0)
    for (const Row& row : rows)
      if (row.level >= 2 && row.naive >= 1e-4 && row.gain(row.analytic) < options.minGain) {
        std::fprintf(stderr, "glint-toksvig-compare: float64 Toksvig gains only %.1f%% at level %u, s = %g (< %.1f%%)\n",
                     100 * row.gain(row.analytic), row.level, row.s, 100 * options.minGain);
        return 3;
      }
  if (options.maxGainLoss >= 0 && worstLoss > options.maxGainLoss) {
    std::fprintf(stderr, "glint-toksvig-compare: the library path loses %.2f percentage points of gain (> %.2f)\n",
                 100 * worstLoss, 100 * options.maxGainLoss);
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  const glint::tools::ParseOutcome parsed = glint::tools::parseToksvigCompareArguments(
      std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  // The pond objects the image is drawn with throw on a failed Vulkan call, and a map too large for the
  // host's memory throws std::bad_alloc: either is one line and exit 1, as every other failure here.
  try {
    return run(options);
  } catch (const std::bad_alloc&) {
    fail("out of host memory");
  } catch (const std::exception& e) {
    fail(e.what());
  }
}
