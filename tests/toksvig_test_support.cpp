#include "toksvig_test_support.h"

#include <glint/toksvig.h>

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "gpu.h"

namespace glint::test {

std::vector<float> bumpyNormals(uint32_t width, uint32_t height, uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<float> noise(-0.35f, 0.35f);
  std::uniform_real_distribution<float> phase(0.0f, 6.2831853f);
  const float px = phase(random), py = phase(random);
  std::vector<float> normals(size_t(width) * height * 3);
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      float n[3] = {0.6f * std::sin(0.21f * x + px) + noise(random), 0.6f * std::cos(0.17f * y + py) + noise(random), 1.0f};
      const float length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (int c = 0; c < 3; ++c) normals[(size_t(y) * width + x) * 3 + c] = n[c] / length;
    }
  return normals;
}

namespace {

template <class T>
void store(std::byte* at, T value) {
  std::memcpy(at, &value, sizeof(T));
}

uint32_t unormCode(float v, float maximum) {
  return uint32_t(std::lround(std::clamp((v + 1.0f) * 0.5f, 0.0f, 1.0f) * maximum));
}

}  // namespace

std::vector<std::byte> encodeNormals(std::span<const float> normals, NormalEncoding encoding, GreenConvention green) {
  const size_t texels = normals.size() / 3;
  const uint32_t texelBytes = bytesPerTexel(encoding);
  std::vector<std::byte> bytes(texels * texelBytes);
  for (size_t i = 0; i < texels; ++i) {
    float n[3] = {normals[i * 3], normals[i * 3 + 1], normals[i * 3 + 2]};
    if (green == GreenConvention::directX) n[1] = -n[1];
    std::byte* texel = bytes.data() + i * texelBytes;
    switch (encoding) {
      case NormalEncoding::rgba8Unorm:
        texel[3] = std::byte{255};
        [[fallthrough]];
      case NormalEncoding::rgb8Unorm:
        for (int c = 0; c < 3; ++c) store(texel + c, uint8_t(unormCode(n[c], 255.0f)));
        break;
      case NormalEncoding::rg8Unorm:
        for (int c = 0; c < 2; ++c) store(texel + c, uint8_t(unormCode(n[c], 255.0f)));
        break;
      case NormalEncoding::rg16Unorm:
        for (int c = 0; c < 2; ++c) store(texel + 2 * c, uint16_t(unormCode(n[c], 65535.0f)));
        break;
      case NormalEncoding::rgba16Unorm:
        for (int c = 0; c < 3; ++c) store(texel + 2 * c, uint16_t(unormCode(n[c], 65535.0f)));
        store(texel + 6, uint16_t(65535));
        break;
      case NormalEncoding::rgba16Float:
        for (int c = 0; c < 3; ++c) store(texel + 2 * c, uint16_t(glm::packHalf1x16(n[c])));
        store(texel + 6, uint16_t(glm::packHalf1x16(1.0f)));
        break;
      case NormalEncoding::rgba32Float:
        for (int c = 0; c < 3; ++c) store(texel + 4 * c, n[c]);
        store(texel + 12, 1.0f);
        break;
    }
  }
  return bytes;
}

std::vector<reference::MipLevel> readChain(const MipChainImage& chain, uint32_t channels, const ImageState& state) {
  std::vector<reference::MipLevel> levels;
  for (uint32_t level = 0; level < chain.mipLevels; ++level) {
    ImageRegion region;
    region.image = chain.image;
    region.format = chain.format;
    region.width = reference::mipSize(chain.width, level);
    region.height = reference::mipSize(chain.height, level);
    region.mipLevel = level;
    region.state = state;
    Result<std::vector<float>> values = device().readImageFloats(region);
    REQUIRE(values.ok());
    levels.push_back({region.width, region.height, channels, std::move(values).value()});
  }
  return levels;
}

Status runOnHost(ToksvigMipGenerator& generator, std::span<const std::byte> pixels, std::span<const float> roughness) {
  Status recorded;
  Status submitted = device().submit([&](VkCommandBuffer cmd) {
    ToksvigMipRecordDesc record;
    record.hostPixels = pixels;
    record.hostRoughness = roughness;
    record.outputsAfter = kTransferSource;
    recorded = generator.record(cmd, record);
  });
  return recorded.ok() ? submitted : recorded;
}

namespace {

// Checks one value, keeping the worst error and the first miss.
void check(ChainError& error, size_t level, uint32_t x, uint32_t y, uint32_t c, float gpu, float lo, float hi) {
  const float ref = 0.5f * (lo + hi);
  const float slack = kRelative * std::max(std::abs(lo), std::abs(hi));
  const bool inside = std::isfinite(gpu) && gpu >= lo - slack && gpu <= hi + slack;
  error.maxError[level][c] = std::max(error.maxError[level][c], std::isfinite(gpu) ? std::abs(gpu - ref) : INFINITY);
  if (!inside) {
    if (error.outside == 0)
      error.firstOutside = "level " + std::to_string(level) + " texel (" + std::to_string(x) + ", " + std::to_string(y) +
                           ") channel " + std::to_string(c) + ": gpu " + std::to_string(gpu) + ", reference [" +
                           std::to_string(lo) + ", " + std::to_string(hi) + "]";
    ++error.outside;
  }
}

bool sameShape(std::span<const reference::MipLevel> a, std::span<const reference::MipLevel> b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].width != b[i].width || a[i].height != b[i].height) return false;
  return true;
}

// f at |Na| - kLength and + kLength: the range the GPU's fp32 sums allow.
template <class F>
void checkPropagated(ChainError& error, size_t level, uint32_t x, uint32_t y, uint32_t c, float gpu, float length, F f) {
  const float a = f(std::clamp(length - kLength, 0.0f, 1.0f)), b = f(std::clamp(length + kLength, 0.0f, 1.0f));
  check(error, level, x, y, c, gpu, std::min(a, b), std::max(a, b));
}

}  // namespace

ChainError compareNormalChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> ref) {
  ChainError error;
  REQUIRE(sameShape(gpu, ref));
  error.maxError.assign(ref.size(), {});
  for (size_t level = 0; level < ref.size(); ++level)
    for (uint32_t y = 0; y < ref[level].height; ++y)
      for (uint32_t x = 0; x < ref[level].width; ++x)
        for (uint32_t c = 0; c < 4; ++c) {
          const float r = ref[level].at(x, y, c);
          check(error, level, x, y, c, gpu[level].at(x, y, c), r - kLength, r + kLength);
        }
  return error;
}

ChainError compareFactorChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> refNormals,
                               float exponent) {
  ChainError error;
  REQUIRE(sameShape(gpu, refNormals));
  error.maxError.assign(refNormals.size(), {});
  for (size_t level = 0; level < refNormals.size(); ++level)
    for (uint32_t y = 0; y < refNormals[level].height; ++y)
      for (uint32_t x = 0; x < refNormals[level].width; ++x) {
        const float length = 1.0f - refNormals[level].at(x, y, 3);
        checkPropagated(error, level, x, y, 0, gpu[level].at(x, y, 0), length,
                        [&](float r) { return toksvig::factor(r, exponent); });
        checkPropagated(error, level, x, y, 1, gpu[level].at(x, y, 1), length,
                        [&](float r) { return toksvig::factor(r, exponent) * exponent; });
      }
  return error;
}

ChainError compareAlphaChains(std::span<const reference::MipLevel> gpu, std::span<const reference::MipLevel> refNormals,
                              std::span<const reference::MipLevel> alphaSquaredChain, float baseAlpha) {
  ChainError error;
  REQUIRE(sameShape(gpu, refNormals));
  error.maxError.assign(refNormals.size(), {});
  for (size_t level = 0; level < refNormals.size(); ++level)
    for (uint32_t y = 0; y < refNormals[level].height; ++y)
      for (uint32_t x = 0; x < refNormals[level].width; ++x) {
        const float length = 1.0f - refNormals[level].at(x, y, 3);
        const float alpha =
            alphaSquaredChain.empty() ? baseAlpha : std::sqrt(std::max(alphaSquaredChain[level].at(x, y, 0), 0.0f));
        checkPropagated(error, level, x, y, 0, gpu[level].at(x, y, 0), length,
                        [&](float r) { return toksvig::ggxAlpha(alpha, r); });
      }
  return error;
}

}  // namespace glint::test
