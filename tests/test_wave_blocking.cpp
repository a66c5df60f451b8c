// Temporal blocking (WaveSimDesc::substepsPerDispatch) against one step per dispatch: the blocked
// shader computes every cell by the same operations in the same order, so the two paths must agree
// bit for bit (tolerance 0) in h, h_prev, the published surface and the non-finite count, for every
// boundary set-up, with obstacles, drops, a moving body and the blend image, over records whose step
// counts are not multiples of the substep limit. Both blocked kernels (WaveBlockedKernel): the register
// strips lavapipe picks, and the shared-memory tiles GPUs pick, forced here.
#include <glint/wave_sim.h>

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "gpu.h"
#include "pipelines.h"
#include "sanitizer_build.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

struct Setup {
  const char* name;
  WaveEdges edges;
  bool everything = false;  // obstacles, drops and a body
  bool blend = false;       // and the blend image (which lands them in the disturbance pass; without
                            // it, the first blocked dispatch lands them at a limit of 2 and with the
                            // tiles, the disturbance pass over their rectangle otherwise)
  uint32_t width = 161, height = 65;  // see compare
  uint32_t stripRows = 64;            // WaveSimDesc::stripRows: the strips' rows, and where rows of them meet
};

std::vector<uint8_t> rocks(uint32_t w, uint32_t h, uint32_t variant, uint32_t stripRows) {
  const uint32_t r = stripRows;
  std::vector<uint8_t> mask(size_t(w) * h, 0);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const bool rock = x >= 30 + variant && x < 36 && y >= 12 && y < 20;  // across the strip border at x = 32
      // Across the corner where four workgroups meet (x = 128: 8 strips of 16; y = stripRows).
      const bool reef = x >= 125 + variant && x < 131 && y + 4 >= r && y < r + 3;
      const bool shore = x + y < 4 + variant;
      const bool pillar = x == w - 2 && y == h / 2;
      if (rock || reef || shore || pillar) mask[size_t(y) * w + x] = 1;
    }
  return mask;
}

void writeBlend(const WaveSim& sim, uint32_t frame) {
  const WaveBlendTarget target = sim.blendTarget();
  std::vector<uint16_t> texels(size_t(target.width) * target.height, 0);
  for (uint32_t y = 3; y < 30; ++y)
    for (uint32_t x = 28; x < 40; ++x) texels[size_t(y) * target.width + x] = glm::packHalf1x16(0.02f * float(frame + x % 3));
  // One infinite splash: the guard must count it and reset it the same way on both paths.
  if (frame == 4) texels[size_t(20) * target.width + 33] = glm::packHalf1x16(std::numeric_limits<float>::infinity());
  ImageRegion region;
  region.image = target.image;
  region.format = target.format;
  region.width = target.width;
  region.height = target.height;
  region.state = target.state;
  GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(texels)), target.state));
}

const char* kernelName(WaveBlockedKernel kernel) {
  return kernel == WaveBlockedKernel::sharedTiles ? "tiles" : "strips";
}

void compare(const Setup& setup, uint32_t substeps, WaveBlockedKernel kernel) {
  INFO("set-up: " << setup.name << ", substepsPerDispatch = " << substeps << ", kernel: " << kernelName(kernel)
                   << ", stripRows = " << setup.stripRows << ", " << setup.width << " x " << setup.height);
  WaveSimDesc desc;
  // Two workgroups of strips across (128 cells each, the second partial) and two strips down (64 rows
  // each, the second one row): every kind of border between blocked strips. 161 = 10 x 16 + 1 and
  // 65 = 64 + 1: the last column lies in the halo of the strip before it, and the last row in the
  // halo of the strips above, so those strips compute the edge cells too. The taller strips' set-ups
  // are 2 x stripRows + 1 high (three rows of strips, the last one row). For the tiles (32 x 32;
  // 161 = 5 x 32 + 1, 65 = 2 x 32 + 1) the last column and row start a tile: an absorbing edge cell
  // there needs its inward neighbour from the tile's halo, and the tile before computes it in its own.
  desc.width = setup.width;
  desc.height = setup.height;
  desc.courantSquared = 0.45f;
  desc.dampingPerSecond = 0.06f;
  desc.edges = setup.edges;
  desc.spongeWidth = 6;
  desc.spongeStrength = 0.2f;
  if (setup.blend) desc.blendFormat = VK_FORMAT_R16_SFLOAT;
  WaveSimDesc oneStep = desc;
  oneStep.substepsPerDispatch = 1;
  desc.substepsPerDispatch = substeps;
  desc.blockedKernel = kernel;
  desc.stripRows = setup.stripRows;
  Result<WaveSim> a = WaveSim::create(test::context(), oneStep);
  GLINT_REQUIRE_OK(a);
  Result<WaveSim> b = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(b);
  WaveSim* sims[2] = {&a.value(), &b.value()};
  if (kernel == WaveBlockedKernel::registerStrips) REQUIRE(b->stripRows() == setup.stripRows);
  const float stripBorder = float(setup.stripRows);

  const std::vector<float> h0 = test::randomField(desc.width, desc.height, 11, 1.0f);
  const std::vector<float> hp0 = test::randomField(desc.width, desc.height, 12, 0.9f);
  for (WaveSim* sim : sims) GLINT_REQUIRE_OK(sim->setState(h0, hp0));
  // Dispatches of 1 to 4 steps; the surface is compared after every frame, since each record publishes,
  // from its last dispatch at a limit of 2 and with the tiles (with a limit of 4, frames of 4 and 8
  // steps publish from a 4-step dispatch), else with the publish pass.
  const uint32_t stepsPerFrame[] = {7, 1, 2, 4, 5, 0, 3, 9, 2, 6, 8};
  size_t surfaceDifferences = 0;  // summed over the frames
  uint32_t total = 0;
  for (uint32_t frame = 0; frame < std::size(stepsPerFrame); ++frame) {
    for (WaveSim* sim : sims) {
      if (setup.everything) {
        if (frame == 0 || frame == 6)
          GLINT_REQUIRE_OK(sim->setObstacles(rocks(desc.width, desc.height, frame == 6 ? 1 : 0, setup.stripRows)));
        if (frame == 8) sim->clearObstacles();
        if (frame == 1 || frame == 7) {
          GLINT_REQUIRE_OK(sim->addDrop({31.5f, 18.2f, 5.0f, -0.3f}));   // across strips
          GLINT_REQUIRE_OK(sim->addDrop({127.6f, stripBorder + 0.3f, 4.0f, 0.25f}));  // across workgroups and rows of strips
          GLINT_REQUIRE_OK(sim->addDrop({0.5f, stripBorder, 3.0f, 0.2f}));            // at a corner
        }
        const float angle = 0.5f * float(frame);
        GLINT_REQUIRE_OK(sim->setBody(0, {75.0f + 55.0f * std::cos(angle), 35.0f + 30.0f * std::sin(angle), angle, 5.0f,
                                          2.0f, 0.2f}));
        if (setup.blend && (frame == 2 || frame == 4)) writeBlend(*sim, frame);
      }
    }
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
      for (WaveSim* sim : sims) sim->recordSteps(cmd, stepsPerFrame[frame]);
    }));
    total += stepsPerFrame[frame];
    const std::vector<glm::vec4> surfaceA = test::readSurface(*sims[0]);
    const std::vector<glm::vec4> surfaceB = test::readSurface(*sims[1]);
    for (size_t i = 0; i < surfaceA.size(); ++i)
      if (surfaceA[i] != surfaceB[i]) ++surfaceDifferences;
  }
  CHECK(surfaceDifferences == 0);
  for (WaveSim* sim : sims) REQUIRE(sim->stepsRecorded() == total);
  const test::HeightField stateA = test::readState(*sims[0]);
  const test::HeightField stateB = test::readState(*sims[1]);
  std::printf("wave blocked (%s, %u) vs one step per dispatch, %-22s after %u steps: max |diff| %.3g (h), %.3g (h_prev); "
              "max |h| %.3g; non-finite %u / %u\n",
              kernelName(kernel), substeps, setup.name, total, test::maxAbsDifference(stateA.current, stateB.current),
              test::maxAbsDifference(stateA.previous, stateB.previous), test::maxAbs(stateA.current),
              sims[0]->nonFiniteCellsWhenIdle(), sims[1]->nonFiniteCellsWhenIdle());
  REQUIRE(stateA.current.size() == stateB.current.size());
  CHECK(std::memcmp(stateA.current.data(), stateB.current.data(), stateA.current.size() * sizeof(float)) == 0);
  CHECK(std::memcmp(stateA.previous.data(), stateB.previous.data(), stateA.previous.size() * sizeof(float)) == 0);
  CHECK(sims[0]->nonFiniteCellsWhenIdle() == sims[1]->nonFiniteCellsWhenIdle());
  if (setup.blend) CHECK(sims[0]->nonFiniteCellsWhenIdle() == 1);  // the one infinite splash
  CHECK(test::maxAbs(stateA.current) > 1e-3);  // still moving: dead water would match trivially
}

}  // namespace

namespace {

// vkCmdDispatch through a Context whose device entry points are the device's own but for this one, which
// counts the dispatches glint records and then makes them: how many dispatches a frame takes.
PFN_vkGetDeviceProcAddr gRealDeviceProcAddr = nullptr;
PFN_vkCmdDispatch gRealCmdDispatch = nullptr;
uint32_t gDispatches = 0;

VKAPI_ATTR void VKAPI_CALL countingCmdDispatch(VkCommandBuffer cmd, uint32_t x, uint32_t y, uint32_t z) {
  ++gDispatches;
  gRealCmdDispatch(cmd, x, y, z);
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL countingDeviceProcAddr(VkDevice device, const char* function) {
  if (std::strcmp(function, "vkCmdDispatch") == 0) return reinterpret_cast<PFN_vkVoidFunction>(&countingCmdDispatch);
  return gRealDeviceProcAddr(device, function);
}

}  // namespace

// Where the blocked step lands the footprints and publishes (the register strips at a limit of 2, the
// seed's frame in one dispatch; the tiles), and where the disturbance and publish passes do (the
// strips' deeper builds, whose step ran about 1.5 times as long with that code in it). The results
// are the same either way (the tests above), so only the dispatch count tells them apart.
TEST_CASE("a frame of two steps with a drop is one dispatch where the blocked step lands and publishes", "[wave]") {
  test::GpuTest gpu;
  ContextDesc contextDesc = test::device().contextDesc();
  gRealDeviceProcAddr =
      contextDesc.getDeviceProcAddr != nullptr ? contextDesc.getDeviceProcAddr : test::device().getDeviceProcAddr();
  gRealCmdDispatch = reinterpret_cast<PFN_vkCmdDispatch>(gRealDeviceProcAddr(test::device().device(), "vkCmdDispatch"));
  REQUIRE(gRealCmdDispatch != nullptr);
  contextDesc.getDeviceProcAddr = &countingDeviceProcAddr;
  Result<Context> context = Context::create(contextDesc);
  GLINT_REQUIRE_OK(context);

  struct Case {
    uint32_t substeps;
    WaveBlockedKernel kernel;
    uint32_t withDrop, withoutDrop;  // dispatches of a later frame of 2 steps
  };
  const Case cases[] = {
      {1, WaveBlockedKernel::automatic, 4, 3},      // disturbance pass, two steps, publish pass
      {2, WaveBlockedKernel::registerStrips, 1, 1}, // the two-level strips do it all
      {4, WaveBlockedKernel::registerStrips, 3, 2}, // disturbance pass, one blocked dispatch, publish pass
      {8, WaveBlockedKernel::registerStrips, 3, 2},
      {2, WaveBlockedKernel::sharedTiles, 1, 1},
      {4, WaveBlockedKernel::sharedTiles, 1, 1},
  };
  for (const Case& c : cases) {
    INFO("substepsPerDispatch = " << c.substeps << ", kernel " << kernelName(c.kernel));
    WaveSimDesc desc;
    desc.width = 80;
    desc.height = 72;
    desc.substepsPerDispatch = c.substeps;
    desc.blockedKernel = c.kernel;
    Result<WaveSim> sim = WaveSim::create(*context, desc);
    GLINT_REQUIRE_OK(sim);
    auto frame = [&](bool drop) {
      if (drop) GLINT_REQUIRE_OK(sim->addDrop({40.5f, 30.2f, 4.0f, 0.3f}));
      gDispatches = 0;
      GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim->recordSteps(cmd, 2); }));
      return gDispatches;
    };
    frame(false);  // the first record also clears and bakes (a whole-grid disturbance pass)
    CHECK(frame(true) == c.withDrop);
    CHECK(frame(false) == c.withoutDrop);
    const std::vector<glm::vec4> surface = test::readSurface(*sim);
    CHECK(surface[size_t(30) * desc.width + 40].x != 0.0f);  // the drop landed and was published
  }
}

// recordSteps takes any uint32_t count: its blocked dispatch count, ceil(count / limit), must not wrap
// (it did near UINT32_MAX: 0 dispatches for 2^32 - 1 steps, the surface published unwritten).
TEST_CASE("the blocked dispatch count of a step count near UINT32_MAX does not wrap", "[wave]") {
  CHECK(detail::divideRoundingUp(0xffffffffu, 2) == 0x80000000u);
  CHECK(detail::divideRoundingUp(0xffffffffu, 8) == 0x20000000u);
  CHECK(detail::divideRoundingUp(0xfffffff9u, 8) == 0x20000000u);
  CHECK(detail::divideRoundingUp(17, 8) == 3);
}

TEST_CASE("blocked steps equal one step per dispatch bit for bit, every boundary set-up", "[wave]") {
  test::GpuTest gpu;
  const Setup setups[] = {
      {"reflective", WaveEdges::all(WaveBoundary::reflective)},
      {"fixed", WaveEdges::all(WaveBoundary::fixed)},
      {"periodic", WaveEdges::all(WaveBoundary::periodic)},
      {"absorbing", WaveEdges::all(WaveBoundary::absorbing)},
      {"sponge", WaveEdges::all(WaveBoundary::sponge)},
      {"mixed", {WaveBoundary::absorbing, WaveBoundary::sponge, WaveBoundary::fixed, WaveBoundary::reflective}},
      {"absorbing x, periodic y", {WaveBoundary::absorbing, WaveBoundary::absorbing, WaveBoundary::periodic, WaveBoundary::periodic}},
      {"periodic x, absorbing y", {WaveBoundary::periodic, WaveBoundary::periodic, WaveBoundary::absorbing, WaveBoundary::absorbing}},
  };
  for (WaveBlockedKernel kernel : {WaveBlockedKernel::registerStrips, WaveBlockedKernel::sharedTiles})
    for (const Setup& setup : setups) compare(setup, 4, kernel);
  // The strips' eight-level builds (a 9-cell halo), at their largest limit. The sanitizer build takes
  // the mixed set-up only: the host code that records them is the four-level builds' (the level count is
  // a specialization constant), and the default build checks every set-up's GPU results.
  for (const Setup& setup : setups)
    if (!test::kSanitizerBuild || std::string(setup.name) == "mixed") compare(setup, 8, WaveBlockedKernel::registerStrips);
  // Taller strips (WaveSimDesc::stripRows), whose rows of strips meet further down: every kind of edge
  // at 8 levels with 128 and 256 rows, and periodic edges (the halo rows wrap) at 4 with 256.
  if (!test::kSanitizerBuild) {
    for (uint32_t rows : {128u, 256u}) {
      Setup tall = setups[5];
      tall.stripRows = rows;
      tall.height = 2 * rows + 1;
      compare(tall, 8, WaveBlockedKernel::registerStrips);
    }
    Setup tall = setups[2];
    tall.stripRows = 256;
    tall.height = 2 * 256 + 1;
    compare(tall, 4, WaveBlockedKernel::registerStrips);
  }
}

TEST_CASE("blocked steps equal one step per dispatch bit for bit with obstacles, drops, a body and blending", "[wave]") {
  test::GpuTest gpu;
  const Setup setups[] = {
      {"everything, absorbing", WaveEdges::all(WaveBoundary::absorbing), true, true},
      {"no blend, periodic", WaveEdges::all(WaveBoundary::periodic), true, false},
      {"no blend, reflective", WaveEdges::all(WaveBoundary::reflective), true, false},
      {"everything, mixed", {WaveBoundary::sponge, WaveBoundary::absorbing, WaveBoundary::reflective, WaveBoundary::fixed}, true, true},
  };
  // Every set-up at a limit of 4; the smaller limits (for the strips, the pipeline's level count is a
  // specialization constant, and a limit of 2 has its own two-level builds; for the tiles, they bring
  // dispatches of 1 and 2 steps that do not publish) with the set-up that has every kind of edge, and
  // the strips' two-level build without Mur's edges with the periodic one. Each four-level strip
  // pipeline costs about 45 ms to create on lavapipe (an eight-level one about 2.5 times that), and
  // several times that to compile on a machine whose shader cache is cold; a tile pipeline about 15 ms.
  for (WaveBlockedKernel kernel : {WaveBlockedKernel::registerStrips, WaveBlockedKernel::sharedTiles}) {
    for (const Setup& setup : setups) compare(setup, 4, kernel);
    for (uint32_t substeps : {2u, 3u}) compare(setups[3], substeps, kernel);
  }
  compare(setups[1], 2, WaveBlockedKernel::registerStrips);
  // The eight-level builds: every set-up at 8 (the sanitizer build: the one with everything and every
  // kind of edge, as above), and at 5, where the build computes fewer levels than it has.
  for (const Setup& setup : setups)
    if (!test::kSanitizerBuild || &setup == &setups[3]) compare(setup, 8, WaveBlockedKernel::registerStrips);
  compare(setups[3], 5, WaveBlockedKernel::registerStrips);
  // Taller strips, the reef and the drops where their rows meet: 256 rows with everything and every
  // kind of edge, and 128 with periodic edges.
  Setup tall = setups[3];
  tall.stripRows = 256;
  tall.height = 2 * 256 + 1;
  compare(tall, 8, WaveBlockedKernel::registerStrips);
  if (!test::kSanitizerBuild) {
    tall = setups[1];
    tall.stripRows = 128;
    tall.height = 2 * 128 + 1;
    compare(tall, 8, WaveBlockedKernel::registerStrips);
  }
}

TEST_CASE("blocked steps equal one step per dispatch bit for bit on grids smaller than a strip or a tile", "[wave]") {
  test::GpuTest gpu;
  // Grids narrower than one strip (16) and one tile (32), and shorter than a strip's 64 rows or just
  // past them, with the fewest cells an edge mode allows, and absorbing edges alone or meeting at a
  // single corner (x min with y max).
  using B = WaveBoundary;
  const Setup setups[] = {
      {"3 x 3, absorbing", WaveEdges::all(B::absorbing), false, false, 3, 3},
      {"2 x 2, periodic", WaveEdges::all(B::periodic), false, false, 2, 2},
      {"13 x 9, absorbing x min and y max", {B::absorbing, B::reflective, B::reflective, B::absorbing}, false, false, 13, 9},
      {"40 x 70, fixed y min, absorbing y max", {B::reflective, B::sponge, B::fixed, B::absorbing}, false, false, 40, 70},
  };
  for (WaveBlockedKernel kernel : {WaveBlockedKernel::registerStrips, WaveBlockedKernel::sharedTiles})
    for (const Setup& setup : setups) compare(setup, 4, kernel);
  compare(setups[2], 2, WaveBlockedKernel::registerStrips);
  for (const Setup& setup : setups) compare(setup, 8, WaveBlockedKernel::registerStrips);
}
