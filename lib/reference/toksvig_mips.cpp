#include <glint/reference/toksvig_mips.h>
#include <glint/toksvig.h>

#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

namespace glint::reference {

uint32_t mipLevelCount(uint32_t width, uint32_t height) {
  if (width == 0 || height == 0) return 0;
  return static_cast<uint32_t>(std::bit_width(std::max(width, height)));
}

uint32_t mipSize(uint32_t size, uint32_t level) {
  const uint32_t shifted = level < 32 ? size >> level : 0;
  return shifted > 0 ? shifted : 1;
}

namespace {

// [begin, end) of the base texels that texel `i` of `level` covers along an axis of `size` base texels.
void axisFootprint(uint32_t size, uint32_t level, uint32_t i, uint32_t& begin, uint32_t& end) {
  const uint32_t count = mipSize(size, level);
  begin = level < 32 ? i << level : 0;
  end = i + 1 == count ? size : (i + 1) << level;
}

}  // namespace

Footprint mipFootprint(uint32_t baseWidth, uint32_t baseHeight, uint32_t level, uint32_t x, uint32_t y) {
  Footprint f;
  axisFootprint(baseWidth, level, x, f.x0, f.x1);
  axisFootprint(baseHeight, level, y, f.y0, f.y1);
  return f;
}

namespace {

double unorm(uint32_t code, double maximum) { return 2.0 * (double(code) / maximum) - 1.0; }

// 2c/255 - 1 for every 8-bit code, so an 8-bit map decodes without a division per channel.
const double* unorm8Table() {
  static const auto table = [] {
    std::array<double, 256> values{};
    for (uint32_t c = 0; c < 256; ++c) values[c] = unorm(c, 255.0);
    return values;
  }();
  return table.data();
}

template <class T>
T load(const std::byte* at) {
  T value;
  std::memcpy(&value, at, sizeof(T));
  return value;
}

// x, y, z of one texel as the encoding says, before the green convention.
void decodeTexel(NormalEncoding encoding, const std::byte* texel, double n[3]) {
  n[0] = n[1] = n[2] = 0.0;
  switch (encoding) {
    case NormalEncoding::rgba8Unorm:
    case NormalEncoding::rgb8Unorm:
      for (int c = 0; c < 3; ++c) n[c] = unorm8Table()[load<uint8_t>(texel + c)];
      return;
    case NormalEncoding::rg8Unorm:
      for (int c = 0; c < 2; ++c) n[c] = unorm8Table()[load<uint8_t>(texel + c)];
      break;
    case NormalEncoding::rg16Unorm:
      for (int c = 0; c < 2; ++c) n[c] = unorm(load<uint16_t>(texel + 2 * c), 65535.0);
      break;
    case NormalEncoding::rgba16Unorm:
      for (int c = 0; c < 3; ++c) n[c] = unorm(load<uint16_t>(texel + 2 * c), 65535.0);
      return;
    case NormalEncoding::rgba16Float:
      for (int c = 0; c < 3; ++c) n[c] = glm::unpackHalf1x16(load<uint16_t>(texel + 2 * c));
      return;
    case NormalEncoding::rgba32Float:
      for (int c = 0; c < 3; ++c) n[c] = load<float>(texel + 4 * c);
      return;
  }
  // Two-channel encodings: z from the unit-length constraint.
  n[2] = std::sqrt(std::max(0.0, 1.0 - n[0] * n[0] - n[1] * n[1]));
}

// Calls visit(level, width, height, sums) for levels 1.. of the chain, where sums holds, per texel and
// channel, the double sum over the texel's footprint (mipFootprint).
template <class Visit>
void forEachLevelSum(uint32_t width, uint32_t height, uint32_t channels, std::span<const float> base, Visit visit) {
  const uint32_t levels = mipLevelCount(width, height);
  std::vector<double> child, parent;
  uint32_t childWidth = width, childHeight = height;
  for (uint32_t level = 1; level < levels; ++level) {
    const uint32_t w = mipSize(width, level), h = mipSize(height, level);
    parent.assign(size_t(w) * h * channels, 0.0);
    // A child (x, y) belongs to parent (min(x / 2, w - 1), min(y / 2, h - 1)): the last parent of an
    // odd-sized axis also takes the odd child.
    auto accumulate = [&](const auto* from) {
      for (uint32_t y = 0; y < childHeight; ++y) {
        double* row = &parent[size_t(std::min(y >> 1, h - 1)) * w * channels];
        const auto* in = from + size_t(y) * childWidth * channels;
        for (uint32_t x = 0; x < childWidth; ++x) {
          double* to = row + size_t(std::min(x >> 1, w - 1)) * channels;
          for (uint32_t c = 0; c < channels; ++c) to[c] += double(in[size_t(x) * channels + c]);
        }
      }
    };
    if (level == 1) {
      accumulate(base.data());
    } else {
      accumulate(child.data());
    }
    visit(level, w, h, parent);
    std::swap(child, parent);
    childWidth = w;
    childHeight = h;
  }
}

double footprintArea(uint32_t width, uint32_t height, uint32_t level, uint32_t x, uint32_t y) {
  const Footprint f = mipFootprint(width, height, level, x, y);
  return double(f.x1 - f.x0) * double(f.y1 - f.y0);
}

// (Na.xyz, 1 - |Na|) from the double average n.
void storeToksvigTexel(const double n[3], float* out) {
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int c = 0; c < 3; ++c) out[c] = float(n[c]);
  out[3] = float(1.0 - length);
}

}  // namespace

Result<std::vector<float>> decodeNormalMap(const NormalMapPixels& pixels, const NormalDecoding& decoding) {
  const uint32_t texelBytes = bytesPerTexel(decoding.encoding);
  if (texelBytes == 0)
    return Status::error(ErrorCode::invalidArgument, "NormalDecoding.encoding = " +
                                                         std::to_string(uint32_t(decoding.encoding)) +
                                                         ": not a NormalEncoding");
  if (pixels.width == 0 || pixels.height == 0)
    return Status::error(ErrorCode::invalidArgument, "NormalMapPixels: size " + std::to_string(pixels.width) +
                                                         " x " + std::to_string(pixels.height) + " is empty");
  const size_t texels = size_t(pixels.width) * pixels.height;
  if (pixels.bytes.size() != texels * texelBytes)
    return Status::error(ErrorCode::invalidArgument,
                         "NormalMapPixels.bytes: " + std::to_string(pixels.bytes.size()) + " bytes for " +
                             std::to_string(pixels.width) + " x " + std::to_string(pixels.height) + " texels of " +
                             toString(decoding.encoding) + " (" + std::to_string(texels * texelBytes) + " expected)");
  std::vector<float> normals(texels * 3);
  for (size_t i = 0; i < texels; ++i) {
    double n[3];
    decodeTexel(decoding.encoding, pixels.bytes.data() + i * texelBytes, n);
    if (decoding.green == GreenConvention::directX) n[1] = -n[1];
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!std::isfinite(length) || length == 0.0) {
      n[0] = n[1] = n[2] = 0.0;
    } else if (decoding.renormalize) {
      const double inverse = 1.0 / length;
      for (double& c : n) c *= inverse;
    }
    for (int c = 0; c < 3; ++c) normals[i * 3 + c] = float(n[c]);
  }
  return normals;
}

std::vector<MipLevel> boxMipChain(uint32_t width, uint32_t height, uint32_t channels, std::span<const float> texels) {
  std::vector<MipLevel> chain;
  chain.push_back(MipLevel{width, height, channels, std::vector<float>(texels.begin(), texels.end())});
  forEachLevelSum(width, height, channels, texels,
                  [&](uint32_t level, uint32_t w, uint32_t h, const std::vector<double>& sums) {
                    MipLevel out{w, h, channels, std::vector<float>(sums.size())};
                    for (uint32_t y = 0; y < h; ++y)
                      for (uint32_t x = 0; x < w; ++x) {
                        const double area = footprintArea(width, height, level, x, y);
                        for (uint32_t c = 0; c < channels; ++c) out.at(x, y, c) = float(sums[(size_t(y) * w + x) * channels + c] / area);
                      }
                    chain.push_back(std::move(out));
                  });
  return chain;
}

std::vector<MipLevel> toksvigMipChain(uint32_t width, uint32_t height, std::span<const float> normals) {
  std::vector<MipLevel> chain;
  MipLevel base{width, height, 4, std::vector<float>(size_t(width) * height * 4)};
  for (size_t i = 0; i < size_t(width) * height; ++i) {
    const double n[3] = {normals[i * 3], normals[i * 3 + 1], normals[i * 3 + 2]};
    storeToksvigTexel(n, &base.texels[i * 4]);
  }
  chain.push_back(std::move(base));
  forEachLevelSum(width, height, 3, normals, [&](uint32_t level, uint32_t w, uint32_t h, const std::vector<double>& sums) {
    MipLevel out{w, h, 4, std::vector<float>(size_t(w) * h * 4)};
    for (uint32_t y = 0; y < h; ++y)
      for (uint32_t x = 0; x < w; ++x) {
        const double area = footprintArea(width, height, level, x, y);
        const double* sum = &sums[(size_t(y) * w + x) * 3];
        const double n[3] = {sum[0] / area, sum[1] / area, sum[2] / area};
        storeToksvigTexel(n, &out.at(x, y, 0));
      }
    chain.push_back(std::move(out));
  });
  return chain;
}

Result<std::vector<MipLevel>> toksvigMipChain(const NormalMapPixels& pixels, const NormalDecoding& decoding) {
  Result<std::vector<float>> normals = decodeNormalMap(pixels, decoding);
  if (!normals) return normals.status();
  return toksvigMipChain(pixels.width, pixels.height, normals.value());
}

namespace {

// One output level of `channels` floats a texel, filled by texel(level, x, y, out).
template <class Texel>
std::vector<MipLevel> derivedMaps(std::span<const MipLevel> chain, uint32_t channels, Texel texel) {
  std::vector<MipLevel> maps;
  for (size_t level = 0; level < chain.size(); ++level) {
    const MipLevel& in = chain[level];
    MipLevel out{in.width, in.height, channels, std::vector<float>(size_t(in.width) * in.height * channels)};
    for (uint32_t y = 0; y < in.height; ++y)
      for (uint32_t x = 0; x < in.width; ++x) texel(level, x, y, 1.0f - in.at(x, y, 3), &out.at(x, y, 0));
    maps.push_back(std::move(out));
  }
  return maps;
}

}  // namespace

std::vector<MipLevel> toksvigFactorMaps(std::span<const MipLevel> chain, float exponent) {
  return derivedMaps(chain, 2, [&](size_t, uint32_t, uint32_t, float length, float* out) {
    out[0] = toksvig::factor(length, exponent);
    out[1] = out[0] * exponent;
  });
}

std::vector<MipLevel> ggxAlphaMaps(std::span<const MipLevel> chain, float baseAlpha) {
  return derivedMaps(chain, 1, [&](size_t, uint32_t, uint32_t, float length, float* out) {
    out[0] = toksvig::ggxAlpha(baseAlpha, length);
  });
}

std::vector<MipLevel> ggxAlphaMaps(std::span<const MipLevel> chain, std::span<const MipLevel> alphaSquaredChain) {
  return derivedMaps(chain, 1, [&](size_t level, uint32_t x, uint32_t y, float length, float* out) {
    const float alphaSquared = alphaSquaredChain[level].at(x, y, 0);
    out[0] = toksvig::ggxAlpha(std::sqrt(std::max(alphaSquared, 0.0f)), length);
  });
}

std::vector<float> alphaSquaredFromRoughness(std::span<const float> roughness, RoughnessUnit unit) {
  std::vector<float> out(roughness.size());
  for (size_t i = 0; i < roughness.size(); ++i) {
    // A non-finite roughness (a corrupt float map) reads as the roughest surface, not as NaN downstream.
    const float r = std::isfinite(roughness[i]) ? std::clamp(roughness[i], 0.0f, 1.0f) : 1.0f;
    const float alpha = unit == RoughnessUnit::perceptual ? r * r : r;
    out[i] = alpha * alpha;
  }
  return out;
}

}  // namespace glint::reference
