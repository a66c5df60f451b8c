// check_mips_files A.exr B.exr: two mip-chain files written by glint-bake mips (one subimage per level)
// are whole chains of the same shape (Vulkan floor sizing down to 1 x 1) and agree value by value
// within |a - b| <= 1e-3 max(|a|, |b|) + 2e-4: fp16 storage of the GPU's chain, and its fp32 sums
// propagated through ft at the exponents the tests use. Prints the largest difference per level.
#include <glint/io.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: check_mips_files A.exr B.exr\n");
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
      const double allowed = 1e-3 * std::max(std::abs(x.pixels[i]), std::abs(y.pixels[i])) + 2e-4;
      if (!(difference <= allowed)) {
        std::fprintf(stderr, "check_mips_files: level %zu, value %zu (channel %zu): %.7g and %.7g\n", level, i,
                     i % x.channels, x.pixels[i], y.pixels[i]);
        return 1;
      }
      worst = std::max(worst, difference);
    }
    std::printf("level %2zu (%u x %u): largest difference %.2e\n", level, w, h, worst);
  }
  return 0;
}
