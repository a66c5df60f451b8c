// SpecularLutBaker against its CPU reference, the reference's measured error bounds, and the GLSL that
// engines include (toksvig.glsl, specular_lut.glsl) against the C++ (toksvig.h, reference/specular_lut.h).
#include <glint/reference.h>
#include <glint/specular_lut.h>
#include <glint/toksvig.h>
#include <glint_shaders/toksvig_functions_test_comp.spv.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <vector>

#include "gpu.h"
#include "pipelines.h"
#include "resources.h"
#include "sanitizer_build.h"
#include "shader_interface.h"
#include "sync.h"

using namespace glint;

namespace {

// GPU vs CPU for an R32F value: lavapipe's pow (exp2(e log2 x)), log2 and exp2 differ from the C library's
// by about 2^-22 in log2 x, which through x^e becomes a relative difference of ~e 2^-22 (e = ft s <= s).
// Measured on lavapipe: at most 4.2e-5 (seed) and 1.1e-4 (warped) relative at s = 512; the bound is
// 2e-6 + 3e-7 s relative (1.6e-4 at s = 512) plus 1e-7 absolute.
double relativeTolerance(double s) { return 2e-6 + 3e-7 * s; }
constexpr double kAbsoluteTolerance = 1e-7;

bool closeFloat(double gpu, double cpu, double s) {
  return std::fabs(gpu - cpu) <= relativeTolerance(s) * std::fabs(cpu) + kAbsoluteTolerance;
}

// The spacing of fp16 values at v (0 <= v <= 1): an R16F store may move a value by up to this much, since
// Vulkan allows it to round toward zero (lavapipe does) as well as to nearest.
double halfStep(double v) {
  if (v < std::ldexp(1.0, -14)) return std::ldexp(1.0, -24);
  int exponent = 0;
  std::frexp(v, &exponent);  // v = m 2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, exponent - 11);
}

// GPU vs CPU for an R16F value (cpu >= 0): one fp16 step, on top of closeFloat's R32F tolerance.
bool closeHalf(double gpu, double cpu, double s) {
  return std::fabs(gpu - cpu) <= halfStep(cpu) + relativeTolerance(s) * cpu + kAbsoluteTolerance;
}

// Reads layer `layer` of a baked table as floats.
std::vector<float> readLayer(const SpecularLutBaker& baker, uint32_t layer) {
  const SpecularLutDesc& desc = baker.desc();
  ImageRegion region;
  region.image = baker.image();
  region.format = desc.format;
  region.width = desc.width;
  region.height = desc.height;
  region.arrayLayer = layer;
  region.state = desc.finalState;
  Result<std::vector<float>> texels = test::device().readImageFloats(region);
  REQUIRE(texels.ok());
  REQUIRE(texels->size() == size_t(desc.width) * desc.height);
  return std::move(texels).value();
}

SpecularLutDesc makeDesc(SpecularLutLayout layout, VkFormat format, std::vector<float> exponents, uint32_t width,
                         uint32_t height) {
  SpecularLutDesc desc;
  desc.layout = layout;
  desc.format = format;
  desc.exponents = std::move(exponents);
  desc.width = width;
  desc.height = height;
  desc.finalState = kSampledByCompute;
  return desc;
}

}  // namespace

TEST_CASE("the seed layout's reference table has the slide's corners", "[specular_lut]") {
  const uint32_t width = 128, height = 128;
  for (float s : {1.0f, 8.0f, 40.0f, 512.0f}) {
    const std::vector<float> table = reference::bakeTable(SpecularLutLayout::seed, width, height, s);
    for (uint32_t i = 0; i < width; ++i) {
      const float x = float(i) / float(width - 1);
      INFO("s = " << s << ", i = " << i);
      // y = 1: |Na| = 1, ft = 1, so the texel is x^s exactly.
      CHECK(table[size_t(height - 1) * width + i] == std::pow(x, s));
      CHECK(table[i] == 0.0f);  // y = 0
    }
    // Past the diagonal x > sqrt(y) a texel holds the value at x = sqrt(y), i.e. ft.
    const uint32_t j = height / 4;
    const float y = float(j) / float(height - 1);
    const float beyond = table[size_t(j) * width + width - 1];
    CHECK(beyond == toksvig::factor(std::sqrt(y), s));
    const double r = std::sqrt(double(y));  // ft written out: r / (r + s (1 - r))
    CHECK(beyond == Approx(r / (r + double(s) * (1.0 - r))).epsilon(1e-6));
  }
}

TEST_CASE("the warped layout's axes invert and its corners are exact", "[specular_lut]") {
  for (float s : {1.0f, 3.0f, 64.0f, 512.0f}) {
    INFO("s = " << s);
    for (float a : {0.0f, 0.1f, 0.5f, 0.9f, 0.99f}) {
      for (float b : {0.05f, 0.3f, 0.7f, 1.0f}) {
        const reference::LutPoint p = reference::warpedPoint(a, b, s);
        const reference::LutCoordinates c = reference::warpedCoordinates(p.nDotH, p.nDotN, s);
        INFO("a = " << a << ", b = " << b);
        CHECK(c.a == Approx(a).margin(2e-5));
        CHECK(c.b == Approx(b).margin(2e-5));
      }
    }
    const std::vector<float> table = reference::bakeTable(SpecularLutLayout::warped, 64, 32, s);
    CHECK(table[size_t(31) * 64] == 1.0f);  // t = 1, |Na| = 1
    for (uint32_t i = 0; i < 64; ++i) CHECK(table[i] == 0.0f);  // |Na| = 0
    CHECK(reference::lookup(SpecularLutLayout::warped, table, 64, 32, s, 0.0f, 0.5f) == 0.0f);
    CHECK(reference::lookup(SpecularLutLayout::warped, table, 64, 32, s, 0.5f, 0.0f) == 0.0f);
    CHECK(reference::lookup(SpecularLutLayout::warped, table, 64, 32, s, 1.0f, 1.0f) == 1.0f);
  }
}

TEST_CASE("roundToHalf rounds to nearest even or toward zero, the two conversions Vulkan allows a store", "[specular_lut]") {
  CHECK(reference::roundToHalf(1.0f) == 1.0f);
  CHECK(reference::roundToHalf(0.0f) == 0.0f);
  const float ulpBelowOne = std::ldexp(1.0f, -11);
  CHECK(reference::roundToHalf(1.0f - ulpBelowOne * 0.4f) == 1.0f);
  CHECK(reference::roundToHalf(1.0f - ulpBelowOne * 0.6f) == 1.0f - ulpBelowOne);
  // A tie between 1 - 2^-11 (odd mantissa) and 1 (even) goes to 1.
  CHECK(reference::roundToHalf(1.0f - ulpBelowOne * 0.5f) == 1.0f);
  CHECK(reference::roundToHalf(std::ldexp(3.0f, -26)) == std::ldexp(1.0f, -24));  // subnormal half
  CHECK(reference::roundToHalf(0.1f) == reference::halfBitsToFloat(0x2e66));
  using reference::HalfRounding;
  CHECK(reference::roundToHalf(1.0f - ulpBelowOne * 0.4f, HalfRounding::towardZero) == 1.0f - ulpBelowOne);
  CHECK(reference::roundToHalf(1.0f, HalfRounding::towardZero) == 1.0f);
  CHECK(reference::roundToHalf(std::ldexp(3.0f, -26), HalfRounding::towardZero) == 0.0f);
  CHECK(reference::roundToHalf(-0.1f, HalfRounding::towardZero) == -reference::halfBitsToFloat(0x2e66));
}

TEST_CASE("the warped layout at 128 x 128 stays under 1e-3 for every exponent from 1 to 512", "[specular_lut]") {
  // Exponents 2^(k/4), k = 0..36, and some in between: every quarter octave from 1 to 512. The sanitizer
  // build (Debug, every access checked) takes every octave only: the same code on the same table sizes,
  // where the whole sweep took two minutes (the default build checks every figure).
  std::vector<float> exponents;
  const int quarterOctaves = test::kSanitizerBuild ? 4 : 1;
  for (int k = 0; k <= 36; k += quarterOctaves) exponents.push_back(std::exp2(float(k) / 4.0f));
  if (!test::kSanitizerBuild)
    for (float s : {5.0f, 12.0f, 40.0f, 100.0f, 300.0f}) exponents.push_back(s);
  for (float s : exponents) {
    std::vector<float> table = reference::bakeTable(SpecularLutLayout::warped, 128, 128, s);
    const reference::LookupError full = reference::measureLookupError(SpecularLutLayout::warped, table, 128, 128, s, 4);
    for (float& texel : table) texel = reference::roundToHalf(texel, reference::HalfRounding::towardZero);
    const reference::LookupError half = reference::measureLookupError(SpecularLutLayout::warped, table, 128, 128, s, 4);
    INFO("s = " << s << ": R32F max " << full.maxError << " at (" << full.maxAtNDotH << ", " << full.maxAtNDotN
                << "), R16F max " << half.maxError);
    CHECK(full.maxError < 1e-4);  // measured 6.9e-5 at most
    CHECK(half.maxError < 1e-3);  // R16F stored toward zero (the worse rounding): measured 5.1e-4 at most
    CHECK(full.rmsError < 2e-5);
  }
}

TEST_CASE("the documented error figures are what the reference measures", "[specular_lut]") {
  // The header's and the README's table (subdivisions 8), each held to 5%.
  struct Row {
    float s;
    double seedMax, seedRms, warpedMax, warpedRms;
  };
  const Row rows[] = {
      {1, 5.866e-2, 1.507e-3, 5.814e-5, 1.387e-5},   {8, 1.466e-2, 2.115e-4, 6.533e-5, 1.714e-5},
      {16, 2.723e-2, 2.139e-4, 6.644e-5, 1.540e-5},  {40, 5.538e-2, 2.910e-4, 6.744e-5, 1.375e-5},
      {64, 7.348e-2, 3.426e-4, 6.786e-5, 1.324e-5},  {128, 9.531e-2, 4.414e-4, 6.856e-5, 1.278e-5},
      {256, 2.072e-1, 7.328e-4, 6.830e-5, 1.250e-5}, {512, 4.127e-1, 1.386e-3, 6.856e-5, 1.227e-5},
  };
  // Four of the rows; the sanitizer build checks the two ends only (the same code, half the time).
  std::vector<Row> checked = {rows[0], rows[2], rows[4], rows[7]};
  if (test::kSanitizerBuild) checked = {rows[0], rows[7]};
  for (const Row& row : checked) {
    INFO("s = " << row.s);
    const std::vector<float> seed = reference::bakeTable(SpecularLutLayout::seed, 128, 128, row.s);
    const std::vector<float> warped = reference::bakeTable(SpecularLutLayout::warped, 128, 128, row.s);
    const reference::LookupError seedError = reference::measureLookupError(SpecularLutLayout::seed, seed, 128, 128, row.s);
    const reference::LookupError warpedError =
        reference::measureLookupError(SpecularLutLayout::warped, warped, 128, 128, row.s);
    CHECK(seedError.maxError == Approx(row.seedMax).epsilon(0.05));
    CHECK(seedError.rmsError == Approx(row.seedRms).epsilon(0.05));
    CHECK(warpedError.maxError == Approx(row.warpedMax).epsilon(0.05));
    CHECK(warpedError.rmsError == Approx(row.warpedRms).epsilon(0.05));
  }
}

TEST_CASE("the GPU bakes the CPU reference's tables", "[specular_lut][gpu]") {
  test::GpuTest gpu;
  const std::vector<float> exponents = {1.0f, 8.0f, 40.0f, 512.0f};
  // Not multiples of the workgroup size, and not square, so the bounds and the axes are both exercised.
  const uint32_t width = 100, height = 75;
  std::vector<SpecularLutBaker> bakers;
  for (SpecularLutLayout layout : {SpecularLutLayout::seed, SpecularLutLayout::warped}) {
    for (VkFormat format : {VK_FORMAT_R32_SFLOAT, VK_FORMAT_R16_SFLOAT}) {
      Result<SpecularLutBaker> baker =
          SpecularLutBaker::create(test::context(), makeDesc(layout, format, exponents, width, height));
      GLINT_REQUIRE_OK(baker);
      bakers.push_back(std::move(baker).value());
    }
  }
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    for (const SpecularLutBaker& baker : bakers) baker.record(cmd);
  }));
  for (const SpecularLutBaker& baker : bakers) {
    const SpecularLutDesc& desc = baker.desc();
    const bool half = desc.format == VK_FORMAT_R16_SFLOAT;
    for (uint32_t layer = 0; layer < exponents.size(); ++layer) {
      const float s = exponents[layer];
      const std::vector<float> gpuTable = readLayer(baker, layer);
      const std::vector<float> cpuTable = reference::bakeTable(desc.layout, width, height, s);
      uint32_t mismatches = 0;
      double worstRelative = 0;
      for (size_t k = 0; k < cpuTable.size(); ++k) {
        const double cpu = cpuTable[k], gpuValue = gpuTable[k];
        const bool close = half ? closeHalf(gpuValue, cpu, s) : closeFloat(gpuValue, cpu, s);
        if (!close) ++mismatches;
        if (!half && cpu > 1e-30) worstRelative = std::max(worstRelative, std::fabs(gpuValue - cpu) / cpu);
      }
      INFO(toString(desc.layout) << (half ? " R16F" : " R32F") << ", s = " << s
                                 << ": worst relative difference (R32F) " << worstRelative);
      CHECK(mismatches == 0);
      // The corners, exactly: |Na| = 0 gives 0; for the seed, y = 1 gives x^s at the texel centres.
      for (uint32_t i = 0; i < width; ++i) CHECK(gpuTable[i] == 0.0f);
      if (desc.layout == SpecularLutLayout::seed) {
        uint32_t offDiagonal = 0;
        for (uint32_t i = 0; i < width; ++i) {
          const double expected = std::pow(double(i) / double(width - 1), double(s));
          const double value = gpuTable[size_t(height - 1) * width + i];
          if (half ? !closeHalf(value, expected, s) : !closeFloat(value, expected, s))
            ++offDiagonal;
        }
        CHECK(offDiagonal == 0);
      }
    }
  }
}

TEST_CASE("a baker records again after its table was read, and hands it out as asked", "[specular_lut][gpu]") {
  test::GpuTest gpu;
  SpecularLutDesc desc = makeDesc(SpecularLutLayout::warped, VK_FORMAT_R16_SFLOAT, {16.0f}, 32, 16);
  desc.finalState = kTransferSource;
  Result<SpecularLutBaker> baker = SpecularLutBaker::create(test::context(), desc);
  GLINT_REQUIRE_OK(baker);
  // Each read must hold the whole reference table (R16F: within one fp16 step).
  const std::vector<float> expected = reference::bakeTable(SpecularLutLayout::warped, 32, 16, 16.0f);
  auto mismatches = [&](const std::vector<float>& texels) {
    REQUIRE(texels.size() == expected.size());
    size_t wrong = 0;
    for (size_t k = 0; k < texels.size(); ++k)
      if (!closeHalf(texels[k], expected[k], 16.0))
        ++wrong;
    return wrong;
  };
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    baker->record(cmd);
    baker->record(cmd);  // its first barrier waits for the copies that kTransferSource allows in between
  }));
  const std::vector<float> texels = readLayer(baker.value(), 0);
  CHECK(mismatches(texels) == 0);
  CHECK(texels[size_t(15) * 32] == 1.0f);
  // Recorded again after that read (its own submit): the table is baked again, whole.
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { baker->record(cmd); }));
  CHECK(mismatches(readLayer(baker.value(), 0)) == 0);
  const VkDescriptorImageInfo info = baker->descriptorImageInfo();
  CHECK(info.imageLayout == VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  CHECK(info.imageView == baker->view());
  CHECK(info.sampler == baker->sampler());
  CHECK(baker->layerCount() == 1);
  // The default hand-out state: sampled by the fragment stage.
  CHECK(SpecularLutDesc{}.finalState.layout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  CHECK(SpecularLutDesc{}.finalState.stages == VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT);
}

TEST_CASE("bad SpecularLutDescs are errors that name the field", "[specular_lut][errors]") {
  test::GpuTest gpu;
  const SpecularLutDesc good = makeDesc(SpecularLutLayout::warped, VK_FORMAT_R16_SFLOAT, {8.0f, 64.0f}, 128, 128);
  auto expectError = [](const SpecularLutDesc& desc, const char* fragment) {
    Result<SpecularLutBaker> baker = SpecularLutBaker::create(test::context(), desc);
    REQUIRE_FALSE(baker.ok());
    CHECK(baker.status().code() == ErrorCode::invalidArgument);
    INFO(baker.message());
    CHECK(baker.message().find(fragment) != std::string::npos);
  };
  SpecularLutDesc desc = good;
  desc.exponents = {};
  expectError(desc, "SpecularLutDesc.exponents is empty");
  desc = good;
  desc.exponents = {8.0f, 0.0f};
  expectError(desc, "SpecularLutDesc.exponents[1] = 0");
  desc.exponents = {-2.0f};
  expectError(desc, "SpecularLutDesc.exponents[0] = -2");
  desc.exponents = {NAN};
  expectError(desc, "SpecularLutDesc.exponents[0] = nan");
  desc.exponents = {INFINITY};
  expectError(desc, "SpecularLutDesc.exponents[0] = inf");
  // A tiny exponent: the warped layout's cosine axis would end at 0 (a NaN lookup); the seed layout
  // holds it.
  desc.exponents = {8.0f, 1e-10f};
  desc.layout = SpecularLutLayout::warped;
  expectError(desc, "SpecularLutDesc.exponents[1] = 0.000000: the warped layout takes exponents from 0.001");
  desc.exponents = {kSpecularLutWarpedMinExponent};
  GLINT_REQUIRE_OK(SpecularLutBaker::create(test::context(), desc));
  desc.exponents = {1e-10f};
  desc.layout = SpecularLutLayout::seed;
  GLINT_REQUIRE_OK(SpecularLutBaker::create(test::context(), desc));
  desc = good;
  desc.exponents.assign(test::context().limits().maxImageArrayLayers + 1, 8.0f);
  expectError(desc, "SpecularLutDesc.exponents has");
  desc = good;
  desc.width = 1;
  expectError(desc, "SpecularLutDesc.width = 1");
  desc = good;
  desc.height = test::context().limits().maxImageDimension2D + 1;
  expectError(desc, "SpecularLutDesc.height = ");
  desc = good;
  desc.format = VK_FORMAT_R8G8B8A8_UNORM;
  expectError(desc, "SpecularLutDesc.format = 37");
  desc = good;
  desc.layout = static_cast<SpecularLutLayout>(7);
  expectError(desc, "SpecularLutDesc.layout = 7");
  desc = good;
  desc.finalState.layout = VK_IMAGE_LAYOUT_UNDEFINED;
  expectError(desc, "SpecularLutDesc.finalState.layout");
  desc = good;
  desc.finalState.layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;  // keeps the contents, but the table is no attachment
  expectError(desc, "SpecularLutDesc.finalState.layout = 2: must be GENERAL");
  desc = good;
  desc.finalState.stages = VK_PIPELINE_STAGE_2_NONE;
  expectError(desc, "SpecularLutDesc.finalState.stages");
  desc = good;
  desc.finalState = {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT};  // no access
  expectError(desc, "SpecularLutDesc.finalState.access = 0: name the accesses that read the table");
  desc = good;
  desc.finalState = kSpecularLutSampledByFragment;  // the default
  {
    test::ComputeOnlyQueue computeOnly;
    expectError(desc, "SpecularLutDesc.finalState.stages = 0x80: names graphics stages (0x80)");
  }
}

namespace {

struct FunctionCase {
  float na[3];
  float s;
  float h[3];
  float alpha;
  float nDotH;
  float nDotN;
  int32_t layer;
  float cosine;
};
static_assert(sizeof(FunctionCase) == 48, "the std430 layout of the shader's Case");

}  // namespace

TEST_CASE("the GLSL Toksvig and LUT functions match the C++ reference", "[specular_lut][gpu][glsl]") {
  test::GpuTest gpu;
  const detail::ContextState& c = test::context().state();
  const std::vector<float> exponents = {1.0f, 8.0f, 40.0f, 512.0f};
  const uint32_t width = 128, height = 128;
  // The seed table in R32F, the warped one in R16F: both formats' sampling gets looked at.
  Result<SpecularLutBaker> seed = SpecularLutBaker::create(
      test::context(), makeDesc(SpecularLutLayout::seed, VK_FORMAT_R32_SFLOAT, exponents, width, height));
  GLINT_REQUIRE_OK(seed);
  Result<SpecularLutBaker> warped = SpecularLutBaker::create(
      test::context(), makeDesc(SpecularLutLayout::warped, VK_FORMAT_R16_SFLOAT, exponents, width, height));
  GLINT_REQUIRE_OK(warped);

  std::vector<FunctionCase> cases;
  const float lengths[] = {0.0f, 1e-4f, 0.01f, 0.3f, 0.7f, 0.9f, 0.99f, 0.999f, 0.9999f, 1.0f};
  const float cosines[] = {0.0f, 1e-30f, 1e-6f, 0.1f, 0.5f, 0.9f, 0.99f, 0.999f, 0.99993f, 1.0f};
  const float alphas[] = {0.05f, 0.3f, 0.9f};
  for (int32_t layer = 0; layer < int32_t(exponents.size()); ++layer) {
    for (float r : lengths) {
      for (float t : cosines) {
        // H turns from case to case, and Na leans away from it by acos(t) towards an azimuth that turns
        // too: every component of both vectors takes part (a function that read only na.z, or dropped
        // na.y, would fail).
        const float polar = 0.37f * float(cases.size() % 7), azimuth = 0.9f * float(cases.size());
        const float h[3] = {std::sin(polar) * std::cos(2.0f * polar), std::sin(polar) * std::sin(2.0f * polar),
                            std::cos(polar)};
        // Two unit vectors perpendicular to h, then the tangent at this azimuth.
        const float e1Raw[3] = {h[2], 0.0f, -h[0]};  // h x (0, 1, 0), non-zero unless h = +-y (never here)
        const float e1Length = std::sqrt(e1Raw[0] * e1Raw[0] + e1Raw[2] * e1Raw[2]);
        const float e1[3] = {e1Raw[0] / e1Length, 0.0f, e1Raw[2] / e1Length};
        const float e2[3] = {h[1] * e1[2] - h[2] * e1[1], h[2] * e1[0] - h[0] * e1[2], h[0] * e1[1] - h[1] * e1[0]};
        const float sine = std::sqrt(1.0f - t * t);
        FunctionCase fc{};
        for (int k = 0; k < 3; ++k) {
          fc.h[k] = h[k];
          fc.na[k] = r * (t * h[k] + sine * (std::cos(azimuth) * e1[k] + std::sin(azimuth) * e2[k]));
        }
        fc.s = exponents[layer];
        fc.alpha = alphas[cases.size() % 3];
        fc.nDotH = r * t;
        fc.nDotN = r * r;
        fc.layer = layer;
        fc.cosine = t;
        cases.push_back(fc);
      }
    }
  }
  const uint32_t count = uint32_t(cases.size());
  const VkDeviceSize resultBytes = VkDeviceSize(count) * gpu::kToksvigFunctionsOutputs * sizeof(float);

  Result<detail::GpuBuffer> caseBuffer = detail::createBuffer(
      c, sizeof(FunctionCase) * count, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, detail::MemoryUse::hostVisible, "cases");
  GLINT_REQUIRE_OK(caseBuffer);
  Result<detail::GpuBuffer> resultBuffer = detail::createBuffer(c, resultBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                                detail::MemoryUse::hostVisible, "results");
  GLINT_REQUIRE_OK(resultBuffer);
  std::memcpy(caseBuffer->mapped, cases.data(), sizeof(FunctionCase) * count);

  const VkDescriptorSetLayoutBinding bindings[] = {
      detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
      detail::computeBinding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER),
      detail::computeBinding(2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER),
      detail::computeBinding(3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER)};
  detail::ComputePipelineDesc pipelineDesc;
  pipelineDesc.name = "toksvig functions test";
  pipelineDesc.spirv = spirv::toksvig_functions_test_comp;
  pipelineDesc.bindings = bindings;
  pipelineDesc.pushConstantSize = sizeof(gpu::ToksvigFunctionsConstants);
  Result<detail::ComputePipeline> pipeline = detail::createComputePipeline(c, pipelineDesc);
  GLINT_REQUIRE_OK(pipeline);
  Result<VkDescriptorPool> pool = detail::createDescriptorPool(c, bindings, 1, "toksvig functions test");
  GLINT_REQUIRE_OK(pool);
  Result<VkDescriptorSet> set = detail::allocateDescriptorSet(c, pool.value(), pipeline->setLayout, "toksvig functions");
  GLINT_REQUIRE_OK(set);
  detail::DescriptorWriter(set.value())
      .storageBuffer(0, caseBuffer->buffer)
      .storageBuffer(1, resultBuffer->buffer)
      .sampledImage(2, seed->view(), seed->sampler())
      .sampledImage(3, warped->view(), warped->sampler())
      .update(c);

  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    seed->record(cmd);
    warped->record(cmd);
    detail::bindCompute(c, cmd, pipeline.value(), set.value());
    detail::pushConstants(c, cmd, pipeline.value(), gpu::ToksvigFunctionsConstants{count});
    c.vk.vkCmdDispatch(cmd, detail::divideRoundingUp(count, gpu::kToksvigFunctionsGroupSize), 1, 1);
    const VkMemoryBarrier2 toHost =
        detail::memoryBarrier(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                              VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    detail::pipelineBarrier(c.vk, cmd, {}, std::span(&toHost, 1));
  }));
  std::vector<float> results(size_t(count) * gpu::kToksvigFunctionsOutputs);
  std::memcpy(results.data(), resultBuffer->mapped, resultBytes);

  std::vector<std::vector<float>> seedTables, warpedTables;
  for (uint32_t layer = 0; layer < exponents.size(); ++layer) {
    seedTables.push_back(readLayer(seed.value(), layer));
    warpedTables.push_back(readLayer(warped.value(), layer));
  }
  // The sampler weighs texels with subTexelPrecisionBits of fraction, not exactly: a lookup may be off by
  // up to 2^-bits of the largest difference between the texels it reads (twice: once per axis).
  const uint32_t subTexelBits = test::context().limits().subTexelPrecisionBits;
  auto footprintSpread = [](const std::vector<float>& table, float u, float v) {
    const int x0 = std::clamp(int(std::floor(u * width - 0.5f)), 0, int(width) - 1);
    const int y0 = std::clamp(int(std::floor(v * height - 0.5f)), 0, int(height) - 1);
    float low = INFINITY, high = -INFINITY;
    for (int y = y0; y <= std::min(y0 + 1, int(height) - 1); ++y)
      for (int x = x0; x <= std::min(x0 + 1, int(width) - 1); ++x) {
        low = std::min(low, table[size_t(y) * width + x]);
        high = std::max(high, table[size_t(y) * width + x]);
      }
    return double(high - low);
  };

  uint32_t failures = 0;
  for (uint32_t i = 0; i < count; ++i) {
    const FunctionCase& fc = cases[i];
    const float r = std::sqrt(fc.nDotN);
    const float* out = &results[size_t(i) * gpu::kToksvigFunctionsOutputs];
    const reference::LutCoordinates ab = reference::warpedCoordinates(fc.nDotH, fc.nDotN, fc.s);
    const float seedU = (std::clamp(fc.nDotH, 0.0f, 1.0f) * (width - 1) + 0.5f) / width;
    const float seedV = (std::clamp(fc.nDotN, 0.0f, 1.0f) * (height - 1) + 0.5f) / height;
    const float warpedU = (ab.a * (width - 1) + 0.5f) / width;
    const float warpedV = (ab.b * (height - 1) + 0.5f) / height;
    const double seedSlack = 2.0 * std::ldexp(footprintSpread(seedTables[fc.layer], seedU, seedV), -int(subTexelBits));
    const double warpedSlack =
        2.0 * std::ldexp(footprintSpread(warpedTables[fc.layer], warpedU, warpedV), -int(subTexelBits));
    // Table coordinates: near t = 1, z = -log2(t) is tiny and the GPU's log2 is accurate there only in
    // absolute terms (~1e-7), which moves a by up to ~s/2 times that: 1e-6 + 2e-7 s (1e-4 = 0.013 texel at
    // s = 512), harmless for the lookups, which are compared with their own tolerance.
    const double coordinateSlack = 1e-6 + 2e-7 * fc.s;
    struct Expected {
      const char* name;
      double value;
      double slack;
    };
    const reference::LutCosineAndLength back = reference::warpedCosineAndLength(ab.a, ab.b, fc.s);
    const float nDotHVector = fc.na[0] * fc.h[0] + fc.na[1] * fc.h[1] + fc.na[2] * fc.h[2];
    const float lengthVector = std::sqrt(fc.na[0] * fc.na[0] + fc.na[1] * fc.na[1] + fc.na[2] * fc.na[2]);
    const toksvig::MipNormal mipNormal = toksvig::normalFromMip(fc.na[0], fc.na[1], fc.na[2], 0.1f * fc.alpha);
    const Expected expected[] = {
        {"toksvigVariance", toksvig::variance(r), 0},
        {"toksvigFactor", toksvig::factor(r, fc.s), 0},
        {"toksvigSpecular(nDotH, r, s)", toksvig::specular(fc.nDotH, r, fc.s), 0},
        {"toksvigSpecular(na, h, s)", toksvig::specular(nDotHVector, lengthVector, fc.s), 0},
        {"toksvigSpecularFromCosine", toksvig::specularFromCosine(fc.cosine, r, fc.s), 0},
        {"toksvigExponentFromAlpha", toksvig::exponentFromAlpha(fc.alpha), 0},
        {"toksvigAlphaFromExponent", toksvig::alphaFromExponent(fc.s), 0},
        {"toksvigGgxAlphaSquared", toksvig::ggxAlphaSquared(fc.alpha, r), 0},
        {"toksvigGgxAlpha", toksvig::ggxAlpha(fc.alpha, r), 0},
        {"toksvigSpecularLutSeed",
         reference::lookup(SpecularLutLayout::seed, seedTables[fc.layer], width, height, fc.s, fc.nDotH, fc.nDotN),
         seedSlack},
        {"toksvigSpecularLutWarped",
         reference::lookup(SpecularLutLayout::warped, warpedTables[fc.layer], width, height, fc.s, fc.nDotH, fc.nDotN),
         warpedSlack},
        {"toksvigLutWarpedCoordinates.a", ab.a, coordinateSlack},
        {"toksvigLutWarpedCoordinates.b", ab.b, coordinateSlack},
        {"toksvigLutWarpedCosineAndLength.cosine", back.cosine, coordinateSlack},
        {"toksvigLutWarpedCosineAndLength.length", back.length, coordinateSlack},
        // A = 0.1 alpha: 0.005, 0.03 or 0.09, shorter or longer than the case's |Na| as the lengths run.
        {"toksvigLengthFromMip", toksvig::lengthFromMip(fc.na[0], fc.na[1], fc.na[2], 0.1f * fc.alpha), 0},
        {"toksvigNormalFromMip.x", mipNormal.x, 0},
        {"toksvigNormalFromMip.y", mipNormal.y, 0},
        {"toksvigNormalFromMip.z", mipNormal.z, 0},
    };
    static_assert(std::size(expected) == gpu::kToksvigFunctionsOutputs);
    for (uint32_t k = 0; k < gpu::kToksvigFunctionsOutputs; ++k) {
      const double value = out[k], want = expected[k].value;
      bool ok = false;
      if (std::isinf(want)) ok = value == want;
      else ok = std::fabs(value - want) <= relativeTolerance(fc.s) * std::fabs(want) + kAbsoluteTolerance + expected[k].slack;
      if (!ok && failures < 20) {
        ++failures;
        UNSCOPED_INFO(expected[k].name << "(|Na| = " << r << ", t = " << fc.cosine << ", s = " << fc.s
                                       << ", alpha = " << fc.alpha << "): GPU " << value << ", C++ " << want);
      }
    }
  }
  CHECK(failures == 0);
  c.vk.vkDestroyDescriptorPool(c.device, pool.value(), c.allocator);
  detail::destroy(c, pipeline.value());
  detail::destroy(c, caseBuffer.value());
  detail::destroy(c, resultBuffer.value());
}
