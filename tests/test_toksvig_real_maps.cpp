// The Toksvig chain of the real CC0 normal maps in examples/data/normals: GPU against the CPU reference
// at every level (both paths on the odd-sized map), with the shortening the maps show printed per level.
#include <glint/io.h>
#include <glint/reference.h>
#include <glint/toksvig_mip_generator.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpu.h"
#include "toksvig_test_support.h"

using namespace glint;

namespace {

const std::string kNormals = std::string(GLINT_EXAMPLE_DATA_DIR) + "/normals/";

double meanLength(const reference::MipLevel& level) {
  double sum = 0;
  for (uint32_t i = 0; i < level.width * level.height; ++i) sum += 1.0 - level.texels[i * 4 + 3];
  return sum / (double(level.width) * level.height);
}

}  // namespace

TEST_CASE("the real normal maps: GPU chain, factor and GGX alpha match the reference at every level",
          "[toksvig][gpu][real]") {
  test::GpuTest gpu;
  const float exponent = 64.0f, baseAlpha = 0.3f;
  struct Run {
    const char* file;
    MipPath path;
  };
  const Run runs[] = {{"pmndrs_normals_0001.png", MipPath::singlePass},
                      {"pmndrs_normals_0008.png", MipPath::singlePass},
                      {"pmndrs_normals_0020.png", MipPath::singlePass},
                      {"pmndrs_normals_0007.png", MipPath::singlePass},
                      {"pmndrs_normals_0007.png", MipPath::perLevel}};
  for (const Run& run : runs) {
    INFO(run.file << (run.path == MipPath::singlePass ? " single pass" : " per level"));
    Result<io::NormalMapFile> map = io::readNormalMap(kNormals + run.file);
    GLINT_REQUIRE_OK(map);
    ToksvigMipGeneratorDesc desc;
    desc.width = map->width;
    desc.height = map->height;
    desc.decoding.encoding = map->encoding;
    desc.path = run.path;
    desc.exponent = exponent;
    desc.roughness = RoughnessSource::constant;
    desc.baseAlpha = baseAlpha;
    Result<ToksvigMipGenerator> generator = ToksvigMipGenerator::create(test::context(), desc);
    GLINT_REQUIRE_OK(generator);
    GLINT_REQUIRE_OK(test::runOnHost(*generator, map->bytes));

    Result<std::vector<reference::MipLevel>> ref = reference::toksvigMipChain(map->pixels(), desc.decoding);
    GLINT_REQUIRE_OK(ref);
    const auto normals = test::readChain(generator->normalMips(), 4, kTransferSource);
    const test::ChainError error = test::compareNormalChains(normals, *ref);
    const test::ChainError factor =
        test::compareFactorChains(test::readChain(generator->toksvigFactorMips(), 2, kTransferSource), *ref, exponent);
    const test::ChainError alpha =
        test::compareAlphaChains(test::readChain(generator->ggxAlphaMips(), 1, kTransferSource), *ref, {}, baseAlpha);
    INFO(error.firstOutside << factor.firstOutside << alpha.firstOutside);
    CHECK(error.outside == 0);
    CHECK(factor.outside == 0);
    CHECK(alpha.outside == 0);

    // The maps are bumpy: the average shortens level by level (the base is renormalized).
    CHECK(std::abs(meanLength((*ref)[0]) - 1.0) < 1e-6);
    CHECK(meanLength(ref->back()) < meanLength((*ref)[1]));

    std::printf("%s (%s), %u x %u. Per level: max |gpu - reference| of Na (x, y, z), of 1 - |Na|, of ft at "
                "s = %g and of GGX alpha' (alpha = %g); mean |Na|\n",
                run.file, run.path == MipPath::singlePass ? "single pass" : "per level", map->width, map->height,
                exponent, baseAlpha);
    for (size_t level = 0; level < ref->size(); ++level) {
      const auto& e = error.maxError[level];
      std::printf("  %2zu  %.2e  %.2e  %.2e  %.2e  %.5f\n", level, std::max({e[0], e[1], e[2]}), e[3],
                  factor.maxError[level][0], alpha.maxError[level][0], meanLength((*ref)[level]));
    }
  }
}
