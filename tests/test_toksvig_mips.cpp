// ToksvigMipGenerator and its CPU reference on synthetic maps: the reference against brute force, the GPU
// (both paths) against the reference, corner cases, every encoding, bad descriptions, and engine images
// coming in and going back in various states with synchronization validation on.
#include <glint/reference.h>
#include <glint/toksvig.h>
#include <glint/toksvig_mip_generator.h>

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>

#include "gpu.h"
#include "resources.h"
#include "toksvig_test_support.h"

using namespace glint;

namespace {

struct Size {
  uint32_t width, height;
};

// The plain average of decoded normals over the footprint, by brute force.
void bruteForceAverage(std::span<const float> normals, uint32_t width, uint32_t height, uint32_t level, uint32_t x,
                       uint32_t y, double out[3]) {
  const reference::Footprint f = reference::mipFootprint(width, height, level, x, y);
  out[0] = out[1] = out[2] = 0.0;
  for (uint32_t by = f.y0; by < f.y1; ++by)
    for (uint32_t bx = f.x0; bx < f.x1; ++bx)
      for (int c = 0; c < 3; ++c) out[c] += normals[(size_t(by) * width + bx) * 3 + c];
  const double count = double(f.x1 - f.x0) * double(f.y1 - f.y0);
  for (int c = 0; c < 3; ++c) out[c] /= count;
}

ToksvigMipGeneratorDesc hostDesc(uint32_t width, uint32_t height, NormalEncoding encoding, MipPath path) {
  ToksvigMipGeneratorDesc desc;
  desc.width = width;
  desc.height = height;
  desc.decoding.encoding = encoding;
  desc.path = path;
  return desc;
}

const char* pathName(MipPath path) { return path == MipPath::singlePass ? "singlePass" : "perLevel"; }

// Runs `desc` on host texels and compares every output with the reference. Returns the normals' errors.
test::ChainError runAndCompare(const ToksvigMipGeneratorDesc& desc, std::span<const std::byte> pixels,
                               std::span<const float> roughness = {}) {
  Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(test::context(), desc);
  GLINT_REQUIRE_OK(generator);
  GLINT_REQUIRE_OK(test::runOnHost(*generator, pixels, roughness));
  Result<std::vector<reference::MipLevel>> ref =
      reference::toksvigMipChain(NormalMapPixels{desc.width, desc.height, pixels}, desc.decoding);
  GLINT_REQUIRE_OK(ref);
  const std::vector<reference::MipLevel> gpu = test::readChain(generator->normalMips(), 4, kTransferSource);
  test::ChainError normals = test::compareNormalChains(gpu, *ref);
  INFO(normals.firstOutside);
  CHECK(normals.outside == 0);
  if (desc.exponent > 0) {
    const auto factor = test::readChain(generator->toksvigFactorMips(), 2, kTransferSource);
    test::ChainError error = test::compareFactorChains(factor, *ref, desc.exponent);
    INFO("factor: " << error.firstOutside);
    CHECK(error.outside == 0);
  }
  if (desc.roughness != RoughnessSource::none) {
    const auto alpha = test::readChain(generator->ggxAlphaMips(), 1, kTransferSource);
    std::vector<reference::MipLevel> alphaSquared;
    if (desc.roughness == RoughnessSource::host)
      alphaSquared = reference::boxMipChain(desc.width, desc.height, 1,
                                            reference::alphaSquaredFromRoughness(roughness, desc.roughnessUnit));
    test::ChainError error = test::compareAlphaChains(alpha, *ref, alphaSquared, desc.baseAlpha);
    INFO("alpha: " << error.firstOutside);
    CHECK(error.outside == 0);
  }
  return normals;
}

}  // namespace

TEST_CASE("mip footprints follow Vulkan's floor sizing and cover the base exactly once", "[toksvig][reference]") {
  for (Size size : {Size{7, 3}, Size{1, 9}, Size{501, 512}, Size{5, 5}, Size{1, 1}}) {
    const uint32_t levels = reference::mipLevelCount(size.width, size.height);
    INFO(size.width << " x " << size.height);
    CHECK(levels == uint32_t(std::bit_width(std::max(size.width, size.height))));
    for (uint32_t level = 0; level < levels; ++level) {
      const uint32_t w = reference::mipSize(size.width, level), h = reference::mipSize(size.height, level);
      CHECK(w == std::max(size.width >> level, 1u));
      std::vector<uint32_t> covered(size_t(size.width) * size.height, 0);
      for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
          const reference::Footprint f = reference::mipFootprint(size.width, size.height, level, x, y);
          // 2^level per axis, up to 2^(level+1) - 1 for the last texel, which takes the odd row/column.
          CHECK(f.x1 - f.x0 >= std::min(1u << level, size.width));
          CHECK(f.x1 - f.x0 < (2u << level));
          for (uint32_t by = f.y0; by < f.y1; ++by)
            for (uint32_t bx = f.x0; bx < f.x1; ++bx) ++covered[size_t(by) * size.width + bx];
        }
      CHECK(std::all_of(covered.begin(), covered.end(), [](uint32_t n) { return n == 1; }));
    }
  }
  // 7 -> 3: the last texel of level 1 takes base columns 4, 5 and 6.
  const reference::Footprint last = reference::mipFootprint(7, 3, 1, 2, 0);
  CHECK(last.x0 == 4);
  CHECK(last.x1 == 7);
  CHECK(last.y1 == 3);
}

TEST_CASE("the reference chain is the plain average of the base over each footprint", "[toksvig][reference]") {
  for (Size size : {Size{7, 3}, Size{1, 9}, Size{13, 6}, Size{37, 70}}) {
    INFO(size.width << " x " << size.height);
    const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 11);
    const std::vector<reference::MipLevel> chain = reference::toksvigMipChain(size.width, size.height, normals);
    REQUIRE(chain.size() == reference::mipLevelCount(size.width, size.height));
    double worst = 0;
    for (uint32_t level = 0; level < chain.size(); ++level)
      for (uint32_t y = 0; y < chain[level].height; ++y)
        for (uint32_t x = 0; x < chain[level].width; ++x) {
          double mean[3];
          bruteForceAverage(normals, size.width, size.height, level, x, y, mean);
          for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(mean[c] - chain[level].at(x, y, c)));
          const double length = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
          worst = std::max(worst, std::abs((1.0 - length) - chain[level].at(x, y, 3)));
        }
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("the reference decodes every encoding and the green convention", "[toksvig][reference]") {
  // One normal with distinct components, renormalization off, so the exact decode shows.
  auto decodeOne = [](NormalEncoding encoding, const std::vector<std::byte>& bytes, GreenConvention green,
                      bool renormalize) {
    NormalDecoding decoding{encoding, green, renormalize};
    Result<std::vector<float>> normals = reference::decodeNormalMap(NormalMapPixels{1, 1, bytes}, decoding);
    REQUIRE(normals.ok());
    return *normals;
  };
  const std::vector<std::byte> rgba8 = {std::byte{0}, std::byte{255}, std::byte{128}, std::byte{7}};
  std::vector<float> n = decodeOne(NormalEncoding::rgba8Unorm, rgba8, GreenConvention::openGL, false);
  CHECK(n[0] == -1.0f);
  CHECK(n[1] == 1.0f);
  CHECK(n[2] == Approx(2.0 * 128 / 255 - 1).epsilon(1e-6));
  n = decodeOne(NormalEncoding::rgb8Unorm, {rgba8.begin(), rgba8.begin() + 3}, GreenConvention::directX, false);
  CHECK(n[1] == -1.0f);

  // Two channels: z from x and y (and the DirectX flip does not touch z).
  const float x = 0.3f, y = -0.4f;
  const std::vector<float> tilted = {x, y, std::sqrt(1 - x * x - y * y)};
  for (NormalEncoding encoding : {NormalEncoding::rg8Unorm, NormalEncoding::rg16Unorm}) {
    INFO(toString(encoding));
    const float step = encoding == NormalEncoding::rg8Unorm ? 1.0f / 255 : 1.0f / 65535;
    n = decodeOne(encoding, test::encodeNormals(tilted, encoding, GreenConvention::directX), GreenConvention::directX, false);
    CHECK(std::abs(n[0] - x) <= step);
    CHECK(std::abs(n[1] - y) <= step);
    CHECK(std::abs(n[2] - tilted[2]) <= 4 * step);
  }
  for (NormalEncoding encoding : {NormalEncoding::rgba16Unorm, NormalEncoding::rgba16Float, NormalEncoding::rgba32Float}) {
    INFO(toString(encoding));
    n = decodeOne(encoding, test::encodeNormals(tilted, encoding), GreenConvention::openGL, false);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(n[c] - tilted[c]) <= 1e-3f);
  }

  // Renormalization; zero and non-finite texels count as the zero vector.
  const std::vector<float> odd = {0.0f, 0.0f, 2.0f, 0.0f, 0.0f, 0.0f, NAN, 0.0f, 1.0f, INFINITY, 0.0f, 0.0f};
  const std::vector<std::byte> bytes = test::encodeNormals(odd, NormalEncoding::rgba32Float);
  for (bool renormalize : {true, false}) {
    Result<std::vector<float>> decoded = reference::decodeNormalMap(
        NormalMapPixels{4, 1, bytes}, NormalDecoding{NormalEncoding::rgba32Float, GreenConvention::openGL, renormalize});
    REQUIRE(decoded.ok());
    CHECK((*decoded)[2] == (renormalize ? 1.0f : 2.0f));
    for (int i = 3; i < 12; ++i) CHECK((*decoded)[i] == 0.0f);
  }

  Result<std::vector<float>> wrongSize =
      reference::decodeNormalMap(NormalMapPixels{2, 2, rgba8}, NormalDecoding{NormalEncoding::rgba8Unorm});
  CHECK(wrongSize.status().code() == ErrorCode::invalidArgument);
  CHECK(wrongSize.message().find("4 bytes") != std::string::npos);
}

TEST_CASE("derived maps follow glint/toksvig.h", "[toksvig][reference]") {
  const std::vector<float> normals = test::bumpyNormals(16, 8, 3);
  const std::vector<reference::MipLevel> chain = reference::toksvigMipChain(16, 8, normals);
  const float s = 32.0f, alpha = 0.2f;
  const auto factor = reference::toksvigFactorMaps(chain, s);
  const auto ggx = reference::ggxAlphaMaps(chain, alpha);
  for (size_t level = 0; level < chain.size(); ++level) {
    const float r = 1.0f - chain[level].at(0, 0, 3);
    CHECK(factor[level].at(0, 0, 0) == toksvig::factor(r, s));
    CHECK(factor[level].at(0, 0, 1) == toksvig::factor(r, s) * s);
    // ft = |Na| / (|Na| + s (1 - |Na|)), written out here rather than through toksvig.h.
    CHECK(factor[level].at(0, 0, 0) == Approx(r / (r + s * (1 - r))).epsilon(1e-5));
    CHECK(ggx[level].at(0, 0, 0) == toksvig::ggxAlpha(alpha, r));
    // alpha'^2 = alpha^2 + 2 (1 - r) / r, the stated convention.
    CHECK(ggx[level].at(0, 0, 0) * ggx[level].at(0, 0, 0) ==
          Approx(std::min(alpha * alpha + 2 * (1 - r) / r, 1.0f)).epsilon(1e-5));
  }
  CHECK(factor.back().at(0, 0, 0) < 1.0f);  // the bumps do shorten the top level
  // A roughness map: alpha^2 averaged over the footprint, then the variance added.
  std::vector<float> roughness(16 * 8);
  for (size_t i = 0; i < roughness.size(); ++i) roughness[i] = (i % 2) ? 0.2f : 0.6f;
  const auto alphaSquared = reference::boxMipChain(16, 8, 1, reference::alphaSquaredFromRoughness(roughness, RoughnessUnit::perceptual));
  const auto fromMap = reference::ggxAlphaMaps(chain, alphaSquared);
  const float meanAlphaSquared = 0.5f * (std::pow(0.2f, 4.0f) + std::pow(0.6f, 4.0f));
  CHECK(alphaSquared[1].at(0, 0, 0) == Approx(meanAlphaSquared).epsilon(1e-6));
  CHECK(fromMap[1].at(0, 0, 0) == Approx(toksvig::ggxAlpha(std::sqrt(meanAlphaSquared), 1.0f - chain[1].at(0, 0, 3))).epsilon(1e-6));
}

TEST_CASE("the GPU chain matches the reference at odd and non-square sizes, on both paths", "[toksvig][gpu]") {
  test::GpuTest gpu;
  // The per-level path and the single pass at every size; the single pass's other block sides (its
  // default here is 8 texels an invocation) at the sizes with the most edges, tiles and levels.
  // 64 x 128 and 128 x 96: every tile inside the map (kAllTilesInterior), and only one side a multiple
  // of the 64-texel tile.
  const std::vector<Size> all = {Size{1, 1},   Size{7, 3},    Size{1, 9},   Size{9, 1},    Size{64, 64},  Size{64, 128},
                                 Size{128, 96}, Size{65, 63}, Size{130, 67}, Size{200, 1}, Size{129, 257}};
  const std::vector<Size> some = {Size{7, 3}, Size{64, 128}, Size{65, 63}, Size{200, 1}, Size{129, 257}};
  struct Variant {
    MipPath path;
    uint32_t blockSide;
    const std::vector<Size>& sizes;
  };
  const Variant variants[] = {
      {MipPath::perLevel, 0, all}, {MipPath::singlePass, 8, all}, {MipPath::singlePass, 4, some}, {MipPath::singlePass, 16, some}};
  for (const auto& [path, blockSide, sizes] : variants)
    for (Size size : sizes) {
      INFO(pathName(path) << " " << blockSide << ", " << size.width << " x " << size.height);
      ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba8Unorm, path);
      desc.singlePassBlockSide = blockSide;
      desc.exponent = 48.0f;
      desc.roughness = RoughnessSource::constant;
      desc.baseAlpha = 0.15f;
      const std::vector<std::byte> pixels =
          test::encodeNormals(test::bumpyNormals(size.width, size.height, size.width * 31 + size.height), desc.decoding.encoding);
      runAndCompare(desc, pixels);
    }
}

TEST_CASE("GPU levels at odd sizes are brute-force averages of the base texels they cover", "[toksvig][gpu]") {
  test::GpuTest gpu;
  for (MipPath path : {MipPath::singlePass, MipPath::perLevel})
    for (Size size : {Size{7, 3}, Size{1, 9}, Size{67, 5}}) {
      INFO(pathName(path) << " " << size.width << " x " << size.height);
      const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 5);
      const std::vector<std::byte> pixels = test::encodeNormals(normals, NormalEncoding::rgba32Float);
      ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba32Float, path);
      Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(test::context(), desc);
      GLINT_REQUIRE_OK(generator);
      GLINT_REQUIRE_OK(test::runOnHost(*generator, pixels));
      const auto chain = test::readChain(generator->normalMips(), 4, kTransferSource);
      Result<std::vector<float>> decoded = reference::decodeNormalMap(NormalMapPixels{size.width, size.height, pixels}, desc.decoding);
      GLINT_REQUIRE_OK(decoded);
      for (uint32_t level = 1; level < chain.size(); ++level)
        for (uint32_t y = 0; y < chain[level].height; ++y)
          for (uint32_t x = 0; x < chain[level].width; ++x) {
            double mean[3];
            bruteForceAverage(*decoded, size.width, size.height, level, x, y, mean);
            for (int c = 0; c < 3; ++c)
              CHECK(std::abs(chain[level].at(x, y, c) - mean[c]) <= test::kRelative * std::abs(mean[c]) + test::kLength);
          }
    }
}

TEST_CASE("the normals-only single pass matches the reference with and without tile edges", "[toksvig][gpu]") {
  test::GpuTest gpu;
  // No factor chain and no roughness: the generator picks the normals-only builds, with the tile-edge
  // code for sizes that have edges (7 x 3, 65 x 63, 129 x 257) and without it for those that have none
  // (1 x 1, 64 x 64, 256 x 128, and 192 x 320, whose 3 x 5 tiles make odd sizes above level 6: 1 x 2 at
  // level 7, whose texels take 3 x 2 and 3 x 3 tiles); packed host texels (RGBA8) and sampled ones (RGBA16F).
  // Also every tile inside the map or not (kAllTilesInterior): 256 x 64 (one tile tall) and 192 x 320
  // are; 128 x 32 and 32 x 128 (one side a multiple of 64, no tile edges, the rest of the tile outside),
  // 128 x 96 and 96 x 128 (one side a multiple, with tile edges) and 32 x 32 are not.
  const Size sizes[] = {Size{1, 1},    Size{7, 3},    Size{32, 32},  Size{64, 64},   Size{65, 63},
                        Size{129, 257}, Size{256, 128}, Size{256, 64}, Size{128, 32}, Size{32, 128},
                        Size{128, 96},  Size{96, 128},  Size{192, 320}};
  for (NormalEncoding encoding : {NormalEncoding::rgba8Unorm, NormalEncoding::rgba16Float})
    for (Size size : sizes) {
      INFO(toString(encoding) << ", " << size.width << " x " << size.height);
      const ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, encoding, MipPath::singlePass);
      REQUIRE(desc.exponent == 0.0f);
      REQUIRE(desc.roughness == RoughnessSource::none);
      const std::vector<std::byte> pixels =
          test::encodeNormals(test::bumpyNormals(size.width, size.height, size.width * 17 + size.height), encoding);
      runAndCompare(desc, pixels);
    }
}

TEST_CASE("every encoding and green convention decodes on the GPU as in the reference", "[toksvig][gpu]") {
  test::GpuTest gpu;
  const NormalEncoding encodings[] = {NormalEncoding::rgba8Unorm, NormalEncoding::rgb8Unorm,   NormalEncoding::rg8Unorm,
                                      NormalEncoding::rg16Unorm,  NormalEncoding::rgba16Unorm, NormalEncoding::rgba16Float,
                                      NormalEncoding::rgba32Float};
  const Size size{70, 33};
  const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 9);
  // Each encoding once, and the green convention and renormalization off on an 8-bit and a float one.
  struct Case {
    NormalEncoding encoding;
    GreenConvention green;
    bool renormalize;
  };
  std::vector<Case> cases;
  for (NormalEncoding encoding : encodings) cases.push_back({encoding, GreenConvention::openGL, true});
  for (NormalEncoding encoding : {NormalEncoding::rg8Unorm, NormalEncoding::rgba16Float}) {
    cases.push_back({encoding, GreenConvention::directX, true});
    cases.push_back({encoding, GreenConvention::directX, false});
    cases.push_back({encoding, GreenConvention::openGL, false});
  }
  for (const auto& [encoding, green, renormalize] : cases) {
    INFO(toString(encoding) << (green == GreenConvention::directX ? " directX" : " openGL")
                            << (renormalize ? " renormalized" : " raw"));
    ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, encoding, MipPath::singlePass);
    desc.decoding.green = green;
    desc.decoding.renormalize = renormalize;
    const std::vector<std::byte> pixels = test::encodeNormals(normals, encoding, green);
    runAndCompare(desc, pixels);
    // The map is the same surface in every encoding: its top level agrees across them.
    Result<std::vector<reference::MipLevel>> chain =
        reference::toksvigMipChain(NormalMapPixels{size.width, size.height, pixels}, desc.decoding);
    GLINT_REQUIRE_OK(chain);
    const std::vector<reference::MipLevel> exact = reference::toksvigMipChain(size.width, size.height, normals);
    for (int c = 0; c < 3; ++c) CHECK(std::abs(chain->back().at(0, 0, c) - exact.back().at(0, 0, c)) < 0.01f);
  }
}

TEST_CASE("a constant map keeps |Na| = 1 and ft = 1; opposite normals give 0 without NaN", "[toksvig][gpu]") {
  test::GpuTest gpu;
  for (MipPath path : {MipPath::singlePass, MipPath::perLevel}) {
    INFO(pathName(path));
    const Size size{96, 40};
    const size_t texels = size_t(size.width) * size.height;
    ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba32Float, path);
    desc.exponent = 4096.0f;  // so that a shortening of one fp16 step below 1 would show in ft
    desc.roughness = RoughnessSource::constant;
    desc.baseAlpha = 0.1f;

    std::vector<float> constant(texels * 3);
    for (size_t i = 0; i < texels; ++i) {
      constant[i * 3] = 0.48f;
      constant[i * 3 + 1] = -0.6f;
      constant[i * 3 + 2] = 0.64f;
    }
    Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(test::context(), desc);
    GLINT_REQUIRE_OK(generator);
    GLINT_REQUIRE_OK(test::runOnHost(*generator, test::encodeNormals(constant, desc.decoding.encoding)));
    auto normals = test::readChain(generator->normalMips(), 4, kTransferSource);
    auto factor = test::readChain(generator->toksvigFactorMips(), 2, kTransferSource);
    auto alpha = test::readChain(generator->ggxAlphaMips(), 1, kTransferSource);
    for (size_t level = 0; level < normals.size(); ++level)
      for (uint32_t i = 0; i < normals[level].width * normals[level].height; ++i) {
        INFO("level " << level);
        const float* texel = &normals[level].texels[i * 4];
        CHECK(std::abs(texel[3]) <= test::kLength);  // 1 - |Na|
        CHECK(texel[0] == Approx(0.48f).epsilon(test::kRelative));
        // What a shader takes from the stored texel: fp16's rounding of x, y, z must not shorten r
        // (lavapipe rounds toward zero: the rounded length of this normal is 0.99953, ft 0.34 at 4096).
        CHECK(toksvig::lengthFromMip(texel[0], texel[1], texel[2], texel[3]) >= 1.0f - test::kLength);
        CHECK(factor[level].texels[i * 2] >= 1.0f - 4096.0f * test::kLength);
        CHECK(alpha[level].texels[i] == Approx(0.1f).epsilon(test::kRelative));
      }

    // +n and -n in a checkerboard: every level above 0 averages to nothing (even sizes).
    std::vector<float> opposite = constant;
    for (uint32_t y = 0; y < size.height; ++y)
      for (uint32_t x = 0; x < size.width; ++x)
        if ((x + y) % 2)
          for (int c = 0; c < 3; ++c) opposite[(size_t(y) * size.width + x) * 3 + c] *= -1.0f;
    GLINT_REQUIRE_OK(test::runOnHost(*generator, test::encodeNormals(opposite, desc.decoding.encoding)));
    normals = test::readChain(generator->normalMips(), 4, kTransferSource);
    factor = test::readChain(generator->toksvigFactorMips(), 2, kTransferSource);
    alpha = test::readChain(generator->ggxAlphaMips(), 1, kTransferSource);
    for (size_t level = 1; level < normals.size(); ++level)
      for (uint32_t i = 0; i < normals[level].width * normals[level].height; ++i) {
        INFO("level " << level);
        for (int c = 0; c < 3; ++c) CHECK(std::abs(normals[level].texels[i * 4 + c]) <= test::kLength);
        CHECK(normals[level].texels[i * 4 + 3] == Approx(1.0f).epsilon(test::kRelative));
        CHECK(std::isfinite(factor[level].texels[i * 2]));
        CHECK(factor[level].texels[i * 2] <= 4096.0f * test::kLength);
        CHECK(alpha[level].texels[i] == 1.0f);
      }
  }
}

TEST_CASE("a roughness map is averaged with the normals, from the host or from an engine image", "[toksvig][gpu]") {
  test::GpuTest gpu;
  const Size size{45, 80};
  const size_t texels = size_t(size.width) * size.height;
  const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 21);
  std::vector<float> roughness(texels);
  for (size_t i = 0; i < texels; ++i) roughness[i] = 0.1f + 0.8f * float((i * 7919) % 97) / 96.0f;

  for (RoughnessUnit unit : {RoughnessUnit::perceptual, RoughnessUnit::alpha}) {
    ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba16Float, MipPath::singlePass);
    desc.roughness = RoughnessSource::host;
    desc.roughnessUnit = unit;
    runAndCompare(desc, test::encodeNormals(normals, desc.decoding.encoding), roughness);
  }
  {
    // A map whose tiles all lie inside it (sides multiples of 64): the single pass without bounds tests.
    const Size inside{128, 64};
    std::vector<float> insideRoughness(size_t(inside.width) * inside.height);
    for (size_t i = 0; i < insideRoughness.size(); ++i) insideRoughness[i] = 0.1f + 0.8f * float((i * 7919) % 97) / 96.0f;
    ToksvigMipGeneratorDesc desc = hostDesc(inside.width, inside.height, NormalEncoding::rgba16Float, MipPath::singlePass);
    desc.roughness = RoughnessSource::host;
    runAndCompare(desc, test::encodeNormals(test::bumpyNormals(inside.width, inside.height, 22), desc.decoding.encoding),
                  insideRoughness);
  }

  // One engine image holding both: normal x, y, z in RGB and perceptual roughness in A (channel 3).
  std::vector<std::byte> packed = test::encodeNormals(normals, NormalEncoding::rgba16Float);
  for (size_t i = 0; i < texels; ++i) {
    const uint16_t half = glm::packHalf1x16(roughness[i]);
    std::memcpy(packed.data() + i * 8 + 6, &half, 2);
  }
  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  imageDesc.width = size.width;
  imageDesc.height = size.height;
  imageDesc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  Result<detail::GpuImage> image = detail::createImage(test::context().state(), imageDesc);
  GLINT_REQUIRE_OK(image);
  ImageRegion region{image->image, imageDesc.format, size.width, size.height};
  GLINT_REQUIRE_OK(test::device().writeImage(region, packed, kSampledByVertexAndFragment));

  ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba16Float, MipPath::perLevel);
  desc.source = MipSource::engineImage;
  desc.sourceImage = {image->image, imageDesc.format, imageDesc.usage, size.width, size.height};
  desc.roughness = RoughnessSource::engineImage;
  desc.roughnessImage = desc.sourceImage;
  desc.roughnessChannel = 3;
  Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(test::context(), desc);
  GLINT_REQUIRE_OK(generator);
  Status recorded;
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    ToksvigMipRecordDesc record;
    record.sourceBefore = kSampledByVertexAndFragment;
    record.sourceAfter = kSampledByVertexAndFragment;
    record.outputsAfter = kTransferSource;
    recorded = generator->record(cmd, record);
  }));
  GLINT_REQUIRE_OK(recorded);
  std::vector<float> roughnessAsStored(texels);
  for (size_t i = 0; i < texels; ++i) roughnessAsStored[i] = glm::unpackHalf1x16(glm::packHalf1x16(roughness[i]));
  Result<std::vector<reference::MipLevel>> ref =
      reference::toksvigMipChain(NormalMapPixels{size.width, size.height, packed}, desc.decoding);
  GLINT_REQUIRE_OK(ref);
  const auto alphaSquared = reference::boxMipChain(
      size.width, size.height, 1, reference::alphaSquaredFromRoughness(roughnessAsStored, RoughnessUnit::perceptual));
  const test::ChainError error = test::compareAlphaChains(test::readChain(generator->ggxAlphaMips(), 1, kTransferSource),
                                                          *ref, alphaSquared, 0.0f);
  INFO(error.firstOutside);
  CHECK(error.outside == 0);
  generator = Status::error(ErrorCode::invalidArgument, "destroyed");  // the generator goes before the image
  detail::destroy(test::context().state(), image.value());
}

TEST_CASE("bad descriptions are refused with the field and value named", "[toksvig][errors]") {
  test::GpuTest gpu;
  Context& context = test::context();
  auto expectError = [&](const ToksvigMipGeneratorDesc& desc, ErrorCode code, const char* fragment) {
    Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(context, desc);
    REQUIRE_FALSE(generator.ok());
    INFO(generator.message());
    CHECK(generator.status().code() == code);
    CHECK(generator.message().find(fragment) != std::string::npos);
  };
  const ToksvigMipGeneratorDesc good = hostDesc(64, 32, NormalEncoding::rgba8Unorm, MipPath::singlePass);
  ToksvigMipGeneratorDesc desc = good;
  desc.width = 0;
  expectError(desc, ErrorCode::invalidArgument, "size 0 x 32");
  desc = good;
  desc.height = context.limits().maxImageDimension2D + 1;
  expectError(desc, ErrorCode::invalidArgument, "maxImageDimension2D");
  desc = good;
  desc.decoding.encoding = NormalEncoding(42);
  expectError(desc, ErrorCode::invalidArgument, "encoding = 42");
  desc = good;
  desc.decoding.green = GreenConvention(3);
  expectError(desc, ErrorCode::invalidArgument, "green = 3");
  desc = good;
  desc.exponent = -1.0f;
  expectError(desc, ErrorCode::invalidArgument, "exponent = -1");
  desc.exponent = NAN;
  expectError(desc, ErrorCode::invalidArgument, "exponent = nan");
  desc = good;
  desc.roughness = RoughnessSource::constant;
  desc.baseAlpha = 1.5f;
  expectError(desc, ErrorCode::invalidArgument, "baseAlpha = 1.5");
  desc = good;
  desc.path = MipPath(9);
  expectError(desc, ErrorCode::invalidArgument, "path = 9");
  desc = good;
  desc.singlePassBlockSide = 5;
  expectError(desc, ErrorCode::invalidArgument, "singlePassBlockSide = 5");

  // Engine images: refused at creation, before anything is recorded or allocated.
  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R8G8B8A8_UNORM;
  imageDesc.width = 64;
  imageDesc.height = 32;
  imageDesc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  Result<detail::GpuImage> image = detail::createImage(context.state(), imageDesc);
  GLINT_REQUIRE_OK(image);
  const EngineImage engine{image->image, imageDesc.format, imageDesc.usage, 64, 32};
  desc = good;
  desc.source = MipSource::engineImage;
  desc.sourceImage = engine;
  desc.sourceImage.image = VK_NULL_HANDLE;
  expectError(desc, ErrorCode::invalidArgument, "sourceImage.image is VK_NULL_HANDLE");
  desc.sourceImage = engine;
  desc.sourceImage.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  expectError(desc, ErrorCode::invalidArgument, "VK_IMAGE_USAGE_SAMPLED_BIT");
  desc.sourceImage = engine;
  desc.sourceImage.width = 63;
  expectError(desc, ErrorCode::invalidArgument, "sourceImage is 63 x 32, the map is 64 x 32");
  desc.sourceImage = engine;
  desc.decoding.encoding = NormalEncoding::rg8Unorm;
  expectError(desc, ErrorCode::unsupportedFormat, "VK_FORMAT_R8G8B8A8_UNORM does not hold rg8Unorm");
  desc.decoding.encoding = NormalEncoding::rgba8Unorm;
  desc.sourceImage.format = VK_FORMAT_R8G8B8A8_SRGB;
  expectError(desc, ErrorCode::unsupportedFormat, "sRGB");
  // lavapipe cannot sample R8G8B8: the format is right for rgb8 and still refused, naming the device limit.
  if (test::device().isLavapipe()) {
    desc.sourceImage.format = VK_FORMAT_R8G8B8_UNORM;
    desc.decoding.encoding = NormalEncoding::rgb8Unorm;
    expectError(desc, ErrorCode::unsupportedFormat, "cannot sample");
  }
  desc = good;
  desc.roughness = RoughnessSource::engineImage;
  desc.roughnessImage = engine;
  desc.roughnessChannel = 4;
  expectError(desc, ErrorCode::invalidArgument, "roughnessChannel = 4");
  desc.roughnessImage.format = VK_FORMAT_R8G8_UNORM;
  desc.roughnessChannel = 2;
  expectError(desc, ErrorCode::invalidArgument, "has 2 channel(s)");
  // Sampleable, but not through the float sampler the roughness is read with.
  desc.roughnessImage.format = VK_FORMAT_R8_UINT;
  desc.roughnessChannel = 0;
  expectError(desc, ErrorCode::unsupportedFormat,
              "roughnessImage.format = VkFormat 13: not a format glint reads roughness from");
  desc.roughnessImage.format = VK_FORMAT_D32_SFLOAT;
  expectError(desc, ErrorCode::unsupportedFormat, "not a format glint reads roughness from");
  // Formats glint reads, with their channel counts (the channel check comes after the device's own).
  desc.roughnessChannel = 3;
  for (VkFormat format : {VK_FORMAT_B10G11R11_UFLOAT_PACK32, VK_FORMAT_E5B9G9R9_UFLOAT_PACK32}) {
    desc.roughnessImage.format = format;
    expectError(desc, ErrorCode::invalidArgument, "has 3 channel(s)");
  }
  desc.roughnessImage.format = VK_FORMAT_ASTC_6x6_SRGB_BLOCK;
  expectError(desc, ErrorCode::unsupportedFormat, "sRGB");
  desc.roughnessImage.format = VK_FORMAT_ASTC_6x6_UNORM_BLOCK;  // read as 4 channels, if the device samples it
  desc.roughnessChannel = 4;
  {
    Result<ToksvigMipGenerator> astc = ToksvigMipGenerator::create(context, desc);
    REQUIRE_FALSE(astc.ok());
    INFO(astc.message());
    CHECK(astc.message().find("not a format glint reads roughness from") == std::string::npos);
    CHECK((astc.message().find("has 4 channel(s)") != std::string::npos ||
           astc.message().find("cannot sample") != std::string::npos));
  }

  // Record-time checks return before anything is recorded.
  Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(context, good);
  GLINT_REQUIRE_OK(generator);
  std::vector<std::byte> pixels(64 * 32 * 4 - 1);
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    ToksvigMipRecordDesc record;
    Status none = generator->record(cmd, record);
    CHECK(none.message().find("no texels were uploaded") != std::string::npos);
    record.hostPixels = pixels;
    Status short1 = generator->record(cmd, record);
    CHECK(short1.code() == ErrorCode::invalidArgument);
    CHECK(short1.message().find("8191 bytes") != std::string::npos);
    pixels.push_back(std::byte{0});
    record.hostPixels = pixels;
    record.outputsAfter.layout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    CHECK(generator->record(cmd, record).message().find("outputsAfter.layout") != std::string::npos);
    record.outputsAfter = kSampledByCompute;
    record.outputsAfter.stages = VK_PIPELINE_STAGE_2_NONE;
    CHECK(generator->record(cmd, record).message().find("outputsAfter.stages = 0") != std::string::npos);
    record.outputsAfter = kSampledByCompute;
    record.outputsAfter.access = VK_ACCESS_2_NONE;
    CHECK(generator->record(cmd, record).message().find("outputsAfter.access = 0") != std::string::npos);
  }));
  CHECK(generator->outputState().layout == VK_IMAGE_LAYOUT_UNDEFINED);  // nothing was recorded

  desc = good;
  desc.source = MipSource::engineImage;
  desc.sourceImage = engine;
  Result<ToksvigMipGenerator> fromImage = ToksvigMipGenerator::create(context, desc);
  GLINT_REQUIRE_OK(fromImage);
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    ToksvigMipRecordDesc record;  // sourceBefore.layout = UNDEFINED
    CHECK(fromImage->record(cmd, record).message().find("sourceBefore.layout = 0") != std::string::npos);
    // Handed back to no stage: the layout change back would be ordered before nothing.
    record.sourceBefore = kSampledByCompute;
    record.sourceAfter = kSampledByCompute;
    record.sourceAfter.stages = VK_PIPELINE_STAGE_2_NONE;
    CHECK(fromImage->record(cmd, record).message().find("sourceAfter.stages = 0") != std::string::npos);
    // Handed back in another layout with no access named: that transition is a write no one would see.
    record.sourceAfter = {VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE};
    CHECK(fromImage->record(cmd, record).message().find("sourceAfter.access = 0: glint moves the normal map from layout 5 to 1") !=
          std::string::npos);
    test::ComputeOnlyQueue computeOnly;  // nothing below is recorded
    record.sourceAfter = kSampledByCompute;
    record.sourceBefore = kSampledByVertexAndFragment;
    CHECK(fromImage->record(cmd, record).message().find("sourceBefore.stages = 0x88: names graphics stages") !=
          std::string::npos);
    record.sourceBefore = kSampledByCompute;
    record.sourceAfter = kSampledByVertexAndFragment;
    CHECK(fromImage->record(cmd, record).message().find("sourceAfter.stages = 0x88") != std::string::npos);
    record.sourceAfter = kSampledByCompute;
    record.outputsAfter = kSampledByVertexAndFragment;
    CHECK(fromImage->record(cmd, record).message().find("outputsAfter.stages = 0x88") != std::string::npos);
  }));
  desc = good;
  desc.roughness = RoughnessSource::engineImage;
  desc.roughnessImage = engine;
  Result<ToksvigMipGenerator> withRoughness = ToksvigMipGenerator::create(context, desc);
  GLINT_REQUIRE_OK(withRoughness);
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
    std::vector<std::byte> texels(64 * 32 * 4);
    ToksvigMipRecordDesc record;
    record.hostPixels = texels;
    record.roughnessBefore = kSampledByCompute;
    record.roughnessAfter = kSampledByCompute;
    record.roughnessAfter.stages = VK_PIPELINE_STAGE_2_NONE;
    CHECK(withRoughness->record(cmd, record).message().find("roughnessAfter.stages = 0") != std::string::npos);
    record.roughnessAfter = {VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE};
    CHECK(withRoughness->record(cmd, record).message().find("roughnessAfter.access = 0: glint moves the roughness map") !=
          std::string::npos);
    test::ComputeOnlyQueue computeOnly;  // nothing below is recorded
    record.roughnessAfter = kSampledByCompute;
    record.roughnessBefore = {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
    CHECK(withRoughness->record(cmd, record).message().find("roughnessBefore.stages = 0x400: names graphics stages") !=
          std::string::npos);
  }));
  CHECK(withRoughness->outputState().layout == VK_IMAGE_LAYOUT_UNDEFINED);  // nothing was recorded
  withRoughness = Status::error(ErrorCode::invalidArgument, "destroyed");
  fromImage = Status::error(ErrorCode::invalidArgument, "destroyed");  // the generators go before the image
  generator = Status::error(ErrorCode::invalidArgument, "destroyed");
  detail::destroy(context.state(), image.value());
}

TEST_CASE("an engine image comes in and goes back in various states with synchronization validation silent",
          "[toksvig][gpu][sync]") {
  test::GpuTest gpu;
  Context& context = test::context();
  const Size size{100, 75};
  const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 2);
  const std::vector<std::byte> pixels = test::encodeNormals(normals, NormalEncoding::rgba8Unorm);
  Result<std::vector<reference::MipLevel>> ref =
      reference::toksvigMipChain(NormalMapPixels{size.width, size.height, pixels}, NormalDecoding{});
  GLINT_REQUIRE_OK(ref);

  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R8G8B8A8_UNORM;
  imageDesc.width = size.width;
  imageDesc.height = size.height;
  imageDesc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                    VK_IMAGE_USAGE_STORAGE_BIT;
  Result<detail::GpuImage> image = detail::createImage(context.state(), imageDesc);
  GLINT_REQUIRE_OK(image);
  const ImageRegion region{image->image, imageDesc.format, size.width, size.height};

  const ImageState transferWritten{VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                                   VK_ACCESS_2_TRANSFER_WRITE_BIT};
  const ImageState computeWritten{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                  VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
  struct Case {
    ImageState before, after, outputs;
  };
  const Case cases[] = {
      {transferWritten, kSampledByVertexAndFragment, kSampledByVertexAndFragment},
      {computeWritten, computeWritten, kTransferSource},
      {kSampledByVertexAndFragment, kTransferSource, {VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT}},
      {kSampledByCompute, kSampledByCompute, kSampledByCompute},
      // Handed back in the layout glint sampled it in, to reads: no access need be named.
      {kSampledByCompute, {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_NONE},
       kSampledByCompute},
  };
  for (MipPath path : {MipPath::singlePass, MipPath::perLevel}) {
    ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba8Unorm, path);
    desc.source = MipSource::engineImage;
    desc.sourceImage = {image->image, imageDesc.format, imageDesc.usage, size.width, size.height};
    desc.exponent = 16.0f;
    Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(context, desc);
    GLINT_REQUIRE_OK(generator);
    for (const Case& c : cases) {
      INFO(pathName(path) << ": source layout " << c.before.layout << " -> " << c.after.layout << ", outputs "
                          << c.outputs.layout);
      // The engine's own write leaves the image in c.before: here an upload, then (for the compute
      // case) the engine's barrier to the state its compute write would leave.
      GLINT_REQUIRE_OK(test::device().writeImage(region, pixels, c.before));
      Status recorded;
      // Two records in one command buffer: the second must wait for the first's outputs and scratch.
      GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
        ToksvigMipRecordDesc record;
        record.sourceBefore = c.before;
        record.sourceAfter = c.after;
        record.outputsAfter = c.outputs;
        recorded = generator->record(cmd, record);
        if (!recorded) return;
        record.sourceBefore = c.after;
        recorded = generator->record(cmd, record);
      }));
      GLINT_REQUIRE_OK(recorded);
      CHECK(generator->outputState().layout == c.outputs.layout);
      const test::ChainError error =
          test::compareNormalChains(test::readChain(generator->normalMips(), 4, generator->outputState()), *ref);
      INFO(error.firstOutside);
      CHECK(error.outside == 0);
      // The source came back in c.after, readable as such.
      ImageRegion back = region;
      back.state = c.after;
      Result<std::vector<std::byte>> bytes = test::device().readImage(back);
      GLINT_REQUIRE_OK(bytes);
      CHECK(std::memcmp(bytes->data(), pixels.data(), pixels.size()) == 0);
      CHECK(test::device().validationMessageCount() == 0);
    }
  }
  detail::destroy(context.state(), image.value());
}

TEST_CASE("an engine image's other mip level and array layer can be the source", "[toksvig][gpu][sync]") {
  test::GpuTest gpu;
  Context& context = test::context();
  // Level 1, layer 1 of a 2-level, 2-layer image holds the map; the rest holds something else.
  const Size size{40, 24};
  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  imageDesc.width = size.width * 2;
  imageDesc.height = size.height * 2;
  imageDesc.mipLevels = 2;
  imageDesc.arrayLayers = 2;
  imageDesc.viewType = VK_IMAGE_VIEW_TYPE_2D_ARRAY;
  imageDesc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  Result<detail::GpuImage> image = detail::createImage(context.state(), imageDesc);
  GLINT_REQUIRE_OK(image);
  const std::vector<float> normals = test::bumpyNormals(size.width, size.height, 8);
  const std::vector<std::byte> pixels = test::encodeNormals(normals, NormalEncoding::rgba16Float);
  const std::vector<std::byte> other = test::encodeNormals(test::bumpyNormals(size.width, size.height, 99), NormalEncoding::rgba16Float);
  for (uint32_t layer = 0; layer < 2; ++layer) {
    ImageRegion region{image->image, imageDesc.format, size.width, size.height, 1, layer};
    GLINT_REQUIRE_OK(test::device().writeImage(region, layer == 1 ? pixels : other, kSampledByCompute));
  }
  {
    ToksvigMipGeneratorDesc desc = hostDesc(size.width, size.height, NormalEncoding::rgba16Float, MipPath::singlePass);
    desc.source = MipSource::engineImage;
    desc.sourceImage = {image->image, imageDesc.format, imageDesc.usage, size.width, size.height, 1, 1};
    Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(context, desc);
    GLINT_REQUIRE_OK(generator);
    Status recorded;
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
      ToksvigMipRecordDesc record;
      record.sourceBefore = kSampledByCompute;
      record.sourceAfter = kSampledByVertexAndFragment;
      record.outputsAfter = kTransferSource;
      recorded = generator->record(cmd, record);
    }));
    GLINT_REQUIRE_OK(recorded);
    Result<std::vector<reference::MipLevel>> ref =
        reference::toksvigMipChain(NormalMapPixels{size.width, size.height, pixels}, desc.decoding);
    GLINT_REQUIRE_OK(ref);
    const test::ChainError error = test::compareNormalChains(test::readChain(generator->normalMips(), 4, kTransferSource), *ref);
    INFO(error.firstOutside);
    CHECK(error.outside == 0);
    // Only level 1, layer 1 changed state: layer 0 is still where the upload left it.
    ImageRegion untouched{image->image, imageDesc.format, size.width, size.height, 1, 0, kSampledByCompute};
    Result<std::vector<std::byte>> bytes = test::device().readImage(untouched);
    GLINT_REQUIRE_OK(bytes);
    CHECK(std::memcmp(bytes->data(), other.data(), other.size()) == 0);
  }
  detail::destroy(context.state(), image.value());
}
