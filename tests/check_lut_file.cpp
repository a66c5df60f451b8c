// Checks a file written by `glint-bake lut`: one subimage per exponent, each size x size with one channel,
// holding the CPU reference's table to the GPU's tolerance (tests/test_specular_lut.cpp states it).
// Usage: check_lut_file FILE LAYOUT FORMAT SIZE S[,S...]   (exit 0 when it holds, 1 with one line otherwise)
#include <glint/io.h>
#include <glint/reference.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: check_lut_file FILE seed|warped r16f|r32f SIZE S[,S...]\n");
    return 2;
  }
  const std::string path = argv[1], layoutName = argv[2], format = argv[3];
  const glint::SpecularLutLayout layout =
      layoutName == "seed" ? glint::SpecularLutLayout::seed : glint::SpecularLutLayout::warped;
  const uint32_t size = uint32_t(std::strtoul(argv[4], nullptr, 10));
  std::vector<float> exponents;
  std::stringstream list(argv[5]);
  for (std::string item; std::getline(list, item, ',');) exponents.push_back(std::strtof(item.c_str(), nullptr));

  glint::Result<std::vector<glint::io::FloatImage>> images = glint::io::readSubimages(path);
  if (!images) {
    std::fprintf(stderr, "check_lut_file: %s\n", images.message().c_str());
    return 1;
  }
  if (images->size() != exponents.size()) {
    std::fprintf(stderr, "check_lut_file: %zu subimages, expected %zu\n", images->size(), exponents.size());
    return 1;
  }
  for (size_t layer = 0; layer < exponents.size(); ++layer) {
    const glint::io::FloatImage& image = (*images)[layer];
    const float s = exponents[layer];
    if (image.width != size || image.height != size || image.channels != 1) {
      std::fprintf(stderr, "check_lut_file: subimage %zu is %u x %u x %u, expected %u x %u x 1\n", layer, image.width,
                   image.height, image.channels, size, size);
      return 1;
    }
    const std::vector<float> expected = glint::reference::bakeTable(layout, size, size, s);
    const double relative = 2e-6 + 3e-7 * s;
    for (size_t i = 0; i < expected.size(); ++i) {
      const double want = expected[i], got = image.pixels[i];
      double allowed = relative * want + 1e-7;
      if (format == "r16f") {
        int exponent = 0;
        std::frexp(want, &exponent);
        allowed += want < std::ldexp(1.0, -14) ? std::ldexp(1.0, -24) : std::ldexp(1.0, exponent - 11);
      }
      if (!(std::fabs(got - want) <= allowed)) {
        std::fprintf(stderr, "check_lut_file: subimage %zu (s = %g) texel (%zu, %zu) = %.9g, the reference says %.9g\n",
                     layer, s, i % size, i / size, got, want);
        return 1;
      }
    }
  }
  std::printf("check_lut_file: %s holds %zu table(s) of %u x %u that match the reference\n", path.c_str(),
              exponents.size(), size, size);
  return 0;
}
