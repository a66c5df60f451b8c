// check_mips_files A.exr B.exr [MAP GREEN RENORMALIZE EXPONENT]: two mip-chain files written by
// glint-bake mips (one subimage per level) are whole chains of the same shape (Vulkan floor sizing down
// to 1 x 1) and agree value by value within |a - b| <= 1e-3 max(|a|, |b|) + 2e-4: fp16 storage of the
// GPU's chain, and its fp32 sums propagated through ft at the exponents the tests use. Prints the largest
// difference per level.
//
// With MAP (the 8-bit normal map both were baked from), GREEN (opengl or directx), RENORMALIZE (on or
// off) and EXPONENT (the --exponent given, 0 for none), each file's level 0 is also held to the map
// decoded here, independently of glint's decoding: n = 2 c / 255 - 1, y negated for directx, divided
// by its length when renormalized; R, G, B = n, A = 1 - |n|, and ft = r / (r + S (1 - r)) with r = |n|.
// So a bake that ignored its options, or read the map wrongly, fails even where the two files agree.
#include <glint/io.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

bool close(double a, double b) { return std::abs(a - b) <= 1e-3 * std::max(std::abs(a), std::abs(b)) + 2e-4; }

// Level 0 of `file` against the map decoded here; returns false (after printing why) on a mismatch.
bool matchesMap(const char* name, const glint::io::FloatImage& level0, const glint::io::FloatImage& map, bool directx,
                bool renormalize, double exponent) {
  const uint32_t expectedChannels = exponent > 0 ? 6 : 4;
  if (map.width != level0.width || map.height != level0.height || map.channels < 3 ||
      level0.channels != expectedChannels) {
    std::fprintf(stderr, "check_mips_files: %s level 0 is %u x %u x %u, the map %u x %u x %u (expected %u channels)\n",
                 name, level0.width, level0.height, level0.channels, map.width, map.height, map.channels,
                 expectedChannels);
    return false;
  }
  double worst = 0;
  for (uint32_t y = 0; y < map.height; ++y)
    for (uint32_t x = 0; x < map.width; ++x) {
      double n[3];
      for (uint32_t c = 0; c < 3; ++c) n[c] = 2.0 * std::round(map.at(x, y, c) * 255.0) / 255.0 - 1.0;
      if (directx) n[1] = -n[1];
      double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (renormalize && length > 0) {
        for (double& v : n) v /= length;
        length = 1.0;
      }
      const double r = std::min(length, 1.0);
      double expected[6] = {n[0], n[1], n[2], 1.0 - length, 0.0, 0.0};
      if (exponent > 0) {
        expected[4] = r / (r + exponent * (1.0 - r));
        expected[5] = expected[4] * exponent;
      }
      for (uint32_t c = 0; c < expectedChannels; ++c) {
        const double value = level0.at(x, y, c);
        if (!close(value, expected[c])) {
          std::fprintf(stderr, "check_mips_files: %s level 0 (%u, %u) channel %u: %.7g, the map gives %.7g\n", name, x,
                       y, c, value, expected[c]);
          return false;
        }
        worst = std::max(worst, std::abs(value - expected[c]));
      }
    }
  std::printf("%s level 0 against the map decoded here: largest difference %.2e\n", name, worst);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 7) {
    std::fprintf(stderr, "usage: check_mips_files A.exr B.exr [MAP opengl|directx on|off EXPONENT]\n");
    return 2;
  }
  glint::Result<std::vector<glint::io::FloatImage>> a = glint::io::readSubimages(argv[1]);
  glint::Result<std::vector<glint::io::FloatImage>> b = glint::io::readSubimages(argv[2]);
  if (!a || !b) {
    std::fprintf(stderr, "check_mips_files: %s\n", (!a ? a : b).message().c_str());
    return 1;
  }
  const uint32_t width = (*a)[0].width, height = (*a)[0].height;
  const size_t levels = size_t(std::bit_width(std::max(width, height)));
  if (a->size() != levels || b->size() != levels) {
    std::fprintf(stderr, "check_mips_files: %zu and %zu subimages, a %u x %u chain has %zu\n", a->size(), b->size(),
                 width, height, levels);
    return 1;
  }
  for (size_t level = 0; level < levels; ++level) {
    const glint::io::FloatImage& x = (*a)[level];
    const glint::io::FloatImage& y = (*b)[level];
    const uint32_t w = std::max(width >> level, 1u), h = std::max(height >> level, 1u);
    if (x.width != w || x.height != h || y.width != w || y.height != h || x.channels != y.channels) {
      std::fprintf(stderr, "check_mips_files: level %zu is %u x %u x %u and %u x %u x %u, expected %u x %u\n", level,
                   x.width, x.height, x.channels, y.width, y.height, y.channels, w, h);
      return 1;
    }
    double worst = 0;
    for (size_t i = 0; i < x.pixels.size(); ++i) {
      const double difference = std::abs(double(x.pixels[i]) - y.pixels[i]);
      if (!close(x.pixels[i], y.pixels[i])) {
        std::fprintf(stderr, "check_mips_files: level %zu, value %zu (channel %zu): %.7g and %.7g\n", level, i,
                     i % x.channels, x.pixels[i], y.pixels[i]);
        return 1;
      }
      worst = std::max(worst, difference);
    }
    std::printf("level %2zu (%u x %u): largest difference %.2e\n", level, w, h, worst);
  }
  if (argc == 7) {
    glint::Result<glint::io::FloatImage> map = glint::io::readImage(argv[3]);
    if (!map) {
      std::fprintf(stderr, "check_mips_files: %s\n", map.message().c_str());
      return 1;
    }
    const bool directx = std::strcmp(argv[4], "directx") == 0;
    const bool renormalize = std::strcmp(argv[5], "on") == 0;
    const double exponent = std::atof(argv[6]);
    if (!matchesMap(argv[1], (*a)[0], map.value(), directx, renormalize, exponent) ||
        !matchesMap(argv[2], (*b)[0], map.value(), directx, renormalize, exponent))
      return 1;
  }
  return 0;
}
