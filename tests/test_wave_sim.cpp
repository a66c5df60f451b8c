// WaveSim held to its CPU reference (glint/reference/wave.h): every boundary mode, obstacles, drops,
// a moving body and the blend image, 1,000 steps, within 1e-5 of the wave's amplitude.
#include <glint/reference/wave.h>
#include <glint/wave_sim.h>

#include <glm/gtc/packing.hpp>

#include <cmath>
#include <cstring>
#include <string>

#include "context_state.h"
#include "gpu.h"
#include "resources.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

constexpr double kTolerance = 1e-5;  // of the amplitude, after 1,000 steps

struct Scenario {
  const char* name;
  WaveEdges edges;
  bool obstacles = false;
  bool drops = false;
  bool body = false;
  VkFormat blend = VK_FORMAT_UNDEFINED;
  float k = 0.45f;
  float damping = 0.999f;  // per step
};

std::vector<uint8_t> obstacleMask(uint32_t w, uint32_t h, uint32_t variant) {
  std::vector<uint8_t> mask(size_t(w) * h, 0);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const bool rock = (x >= w / 3 && x < w / 3 + 4 && y >= h / 4 && y < h / 4 + 6 + variant * 3);
      const bool shore = x + y < 5 + variant;  // a corner of land, touching two edges
      const bool pillar = variant == 1 && x == w - 2 && y == h / 2;  // next to an edge cell
      if (rock || shore || pillar) mask[size_t(y) * w + x] = 255;
    }
  return mask;
}

// Writes `values` (one per cell, red channel) into the blend image and returns what fp16 made of them.
std::vector<float> writeBlend(const WaveSim& sim, const std::vector<float>& values) {
  const WaveBlendTarget target = sim.blendTarget();
  const uint32_t channels = target.format == VK_FORMAT_R16_SFLOAT ? 1 : 4;
  std::vector<uint16_t> texels(values.size() * channels, 0);
  std::vector<float> stored(values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    texels[i * channels] = glm::packHalf1x16(values[i]);
    stored[i] = glm::unpackHalf1x16(texels[i * channels]);
    if (channels == 4) texels[i * channels + 1] = glm::packHalf1x16(5.0f);  // ignored channels
  }
  ImageRegion region;
  region.image = target.image;
  region.format = target.format;
  region.width = target.width;
  region.height = target.height;
  region.state = target.state;
  GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(texels)), target.state));
  return stored;
}

void runScenario(const Scenario& scenario) {
  test::GpuTest gpu;
  INFO("scenario: " << scenario.name);
  WaveSimDesc desc;
  desc.width = 45;  // neither a multiple of the workgroup size nor square
  desc.height = 37;
  desc.courantSquared = scenario.k;
  desc.stepRate = 60.0f;
  desc.dampingPerSecond = float(-std::log(double(scenario.damping)) * 60.0);
  desc.edges = scenario.edges;
  desc.spongeWidth = 6;
  desc.spongeStrength = 0.2f;
  desc.blendFormat = scenario.blend;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  reference::WaveReference cpu(test::referenceParameters(sim, desc));

  const float amplitude = 1.0f;
  const std::vector<float> h0 = test::randomField(desc.width, desc.height, 7, amplitude);
  const std::vector<float> hp0 = test::randomField(desc.width, desc.height, 8, amplitude * 0.2f);
  std::vector<float> hPrev(h0.size());
  for (size_t i = 0; i < h0.size(); ++i) hPrev[i] = h0[i] - hp0[i] * 0.1f;  // moving, not at rest
  GLINT_REQUIRE_OK(sim.setState(h0, hPrev));
  cpu.setState(h0, hPrev);

  for (uint32_t frame = 0; frame < 10; ++frame) {
    if (scenario.obstacles && (frame == 0 || frame == 6)) {
      const std::vector<uint8_t> mask = obstacleMask(desc.width, desc.height, frame == 6 ? 1 : 0);
      GLINT_REQUIRE_OK(sim.setObstacles(mask));
      cpu.setObstacles(mask);
    }
    if (scenario.drops && (frame == 2 || frame == 5)) {
      const WaveDrop drops[] = {{10.3f, 12.8f, 4.0f, -0.3f}, {44.9f, 0.2f, 6.5f, 0.25f}, {30.0f, 20.0f, 2.5f, 0.1f}};
      for (const WaveDrop& drop : drops) {
        GLINT_REQUIRE_OK(sim.addDrop(drop));
        cpu.addDrop(drop);
      }
    }
    if (scenario.body) {
      const float angle = 0.4f * float(frame);
      const WaveBody boat{22.5f + 9.0f * std::cos(angle), 18.5f + 7.0f * std::sin(angle), angle + 1.5708f, 5.0f, 2.0f,
                          0.2f};
      GLINT_REQUIRE_OK(sim.setBody(1, boat));
      cpu.setBody(1, boat);
    }
    if (scenario.blend != VK_FORMAT_UNDEFINED && (frame == 3 || frame == 4)) {
      std::vector<float> splash(h0.size(), 0.0f);
      for (uint32_t y = 5; y < 15; ++y)
        for (uint32_t x = 20; x < 32; ++x) splash[size_t(y) * desc.width + x] = 0.05f * float(frame) + 0.01f * float(x - 20);
      cpu.addDisplacement(writeBlend(sim, splash));
    }
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 100); }));
    cpu.applyDisturbances();
    cpu.step(100);
  }
  REQUIRE(sim.stepsRecorded() == 1000);
  const test::HeightField gpuState = test::readState(sim);
  const double current = test::maxAbsDifference(gpuState.current, cpu.heights());
  const double previous = test::maxAbsDifference(gpuState.previous, cpu.previousHeights());
  const double scale = std::max(double(amplitude), test::maxAbs(cpu.heights()));
  std::printf("wave GPU vs CPU, %-28s after 1000 steps: max |diff| = %.3g (h), %.3g (h_prev); max |h| = %.3g\n",
              scenario.name, current, previous, test::maxAbs(cpu.heights()));
  CHECK(current <= kTolerance * scale);
  CHECK(previous <= kTolerance * scale);
  // The water still moves (absorbing edges let most of it leave): a dead simulation would match trivially.
  CHECK(test::maxAbs(cpu.heights()) > 1e-3);
  if (scenario.obstacles) {
    for (size_t i = 0; i < cpu.obstacles().size(); ++i)
      if (cpu.obstacles()[i] != 0) REQUIRE(gpuState.current[i] == 0.0f);
  }
  CHECK(sim.nonFiniteCellsWhenIdle() == 0);
}

}  // namespace

TEST_CASE("WaveSim matches the CPU reference for every boundary mode", "[wave]") {
  runScenario({"reflective", WaveEdges::all(WaveBoundary::reflective)});
  runScenario({"fixed", WaveEdges::all(WaveBoundary::fixed)});
  runScenario({"periodic", WaveEdges::all(WaveBoundary::periodic)});
  runScenario({"absorbing", WaveEdges::all(WaveBoundary::absorbing)});
  runScenario({"sponge", WaveEdges::all(WaveBoundary::sponge)});
  runScenario({"mixed", {WaveBoundary::absorbing, WaveBoundary::sponge, WaveBoundary::fixed, WaveBoundary::reflective}});
  runScenario({"absorbing x, periodic y",
               {WaveBoundary::absorbing, WaveBoundary::absorbing, WaveBoundary::periodic, WaveBoundary::periodic}});
}

TEST_CASE("WaveSim matches the CPU reference with obstacles, drops, a moving body and the blend image", "[wave]") {
  Scenario all{"everything, absorbing", WaveEdges::all(WaveBoundary::absorbing)};
  all.obstacles = all.drops = all.body = true;
  all.blend = VK_FORMAT_R16_SFLOAT;
  runScenario(all);
  Scenario mixed{"everything, mixed, RGBA16F",
                 {WaveBoundary::sponge, WaveBoundary::absorbing, WaveBoundary::reflective, WaveBoundary::fixed}};
  mixed.obstacles = mixed.drops = mixed.body = true;
  mixed.blend = VK_FORMAT_R16G16B16A16_SFLOAT;
  runScenario(mixed);
  Scenario periodic{"obstacles and drops, periodic", WaveEdges::all(WaveBoundary::periodic)};
  periodic.obstacles = periodic.drops = true;
  periodic.damping = 1.0f;
  periodic.k = 0.5f;
  runScenario(periodic);
}

TEST_CASE("an obstacle mask copied from an engine image acts as one set from host data", "[wave]") {
  test::GpuTest gpu;
  const detail::ContextState& c = test::context().state();
  WaveSimDesc desc;
  desc.width = 33;
  desc.height = 27;
  desc.courantSquared = 0.35f;
  desc.edges = WaveEdges::all(WaveBoundary::absorbing);
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  reference::WaveReference cpu(test::referenceParameters(sim, desc));

  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R8_UNORM;
  imageDesc.width = desc.width;
  imageDesc.height = desc.height;
  imageDesc.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
  imageDesc.name = "engine obstacle image";
  Result<detail::GpuImage> image = detail::createImage(c, imageDesc);
  GLINT_REQUIRE_OK(image);
  ImageRegion region;
  region.image = image->image;
  region.format = VK_FORMAT_R8_UNORM;
  region.width = desc.width;
  region.height = desc.height;
  WaveObstacleImage source;
  source.image = image->image;
  source.format = VK_FORMAT_R8_UNORM;
  source.usage = imageDesc.usage;
  source.width = desc.width;
  source.height = desc.height;
  source.state = kTransferSource;

  const std::vector<float> h = test::randomField(desc.width, desc.height, 17, 1.0f);
  GLINT_REQUIRE_OK(sim.setState(h));
  cpu.setState(h);
  for (uint32_t variant = 0; variant < 2; ++variant) {
    const std::vector<uint8_t> mask = obstacleMask(desc.width, desc.height, variant);
    GLINT_REQUIRE_OK(test::device().writeImage(region, std::as_bytes(std::span(mask)), kTransferSource));
    region.state = kTransferSource;
    // The first copy comes before the first record, the second between two of them.
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
      GLINT_REQUIRE_OK(sim.recordObstacleCopy(cmd, source));
      sim.recordSteps(cmd, 150);
    }));
    cpu.setObstacles(mask);
    cpu.applyDisturbances();
    cpu.step(150);
  }
  const test::HeightField field = test::readState(sim);
  CHECK(test::maxAbsDifference(field.current, cpu.heights()) <= kTolerance);
  for (size_t i = 0; i < field.current.size(); ++i)
    if (cpu.obstacles()[i] != 0) REQUIRE(field.current[i] == 0.0f);
  CHECK(test::maxAbs(cpu.heights()) > 0.01);
  detail::destroy(c, image.value());
}

// A periodic grid has no edge: a drop and a boat that cross the seams must land on both sides and make
// the same waves as the same disturbances away from the seams, shifted. Grid A gets them across both
// seams (the drop over the corner, the boat over the x seam, moving), grid B the same moved by
// (+30, -19) cells, into the middle; A must equal B shifted back, on the GPU and in the reference.
TEST_CASE("drops and bodies across a periodic seam land on both sides, as anywhere else", "[wave]") {
  test::GpuTest gpu;
  constexpr uint32_t kWidth = 64, kHeight = 40;
  constexpr int32_t kShiftX = 30, kShiftY = -19;
  WaveSimDesc desc;
  desc.width = kWidth;
  desc.height = kHeight;
  desc.courantSquared = 0.3f;
  desc.stepRate = 60.0f;
  desc.edges = WaveEdges::all(WaveBoundary::periodic);
  auto wrapped = [](float v, float size) { return v >= size ? v - size : (v < 0.0f ? v + size : v); };
  struct Grid {
    WaveSim sim;
    reference::WaveReference cpu;
  };
  std::vector<Grid> grids;
  for (int g = 0; g < 2; ++g) {
    Result<WaveSim> created = WaveSim::create(test::context(), desc);
    GLINT_REQUIRE_OK(created);
    reference::WaveReference cpu(test::referenceParameters(created.value(), desc));
    grids.push_back({std::move(created.value()), std::move(cpu)});
  }
  for (uint32_t frame = 0; frame < 6; ++frame) {
    for (int g = 0; g < 2; ++g) {
      const float dx = g == 0 ? 0.0f : float(kShiftX), dy = g == 0 ? 0.0f : float(kShiftY);
      Grid& grid = grids[size_t(g)];
      if (frame == 0) {
        const WaveDrop drop{wrapped(1.5f + dx, kWidth), wrapped(38.5f + dy, kHeight), 5.0f, -0.2f};
        GLINT_REQUIRE_OK(grid.sim.addDrop(drop));
        grid.cpu.addDrop(drop);
      }
      const WaveBody boat{wrapped(60.0f + 0.9f * float(frame) + dx, kWidth), wrapped(25.0f + dy, kHeight), 0.3f, 6.0f,
                          2.5f, 0.1f};
      GLINT_REQUIRE_OK(grid.sim.setBody(0, boat));
      grid.cpu.setBody(0, boat);
      GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { grid.sim.recordSteps(cmd, 10); }));
      grid.cpu.applyDisturbances();
      grid.cpu.step(10);
    }
  }
  const test::HeightField a = test::readState(grids[0].sim), b = test::readState(grids[1].sim);
  const std::vector<float> &cpuA = grids[0].cpu.heights(), &cpuB = grids[1].cpu.heights();
  double gpuDifference = 0, cpuDifference = 0, gpuVsCpu = 0;
  for (uint32_t y = 0; y < kHeight; ++y) {
    for (uint32_t x = 0; x < kWidth; ++x) {
      const size_t i = size_t(y) * kWidth + x;
      const size_t j = size_t((int32_t(y) + kShiftY + int32_t(kHeight)) % int32_t(kHeight)) * kWidth +
                       size_t((int32_t(x) + kShiftX) % int32_t(kWidth));
      gpuDifference = std::max(gpuDifference, double(std::abs(a.current[i] - b.current[j])));
      cpuDifference = std::max(cpuDifference, double(std::abs(cpuA[i] - cpuB[j])));
      gpuVsCpu = std::max(gpuVsCpu, double(std::abs(a.current[i] - cpuA[i])));
    }
  }
  const double scale = test::maxAbs(cpuB);
  std::printf("periodic seams: max |A - B shifted| = %.3g (GPU), %.3g (reference), max |GPU - reference| = %.3g; "
              "max |h| = %.3g\n", gpuDifference, cpuDifference, gpuVsCpu, scale);
  REQUIRE(scale > 1e-3);  // the disturbances made waves
  CHECK(gpuDifference <= kTolerance * scale);
  CHECK(cpuDifference <= kTolerance * scale);
  CHECK(gpuVsCpu <= kTolerance * scale);
  // The boat's displaced volume is all there: both grids hold the same total.
  CHECK(std::abs(test::sum(a.current) - test::sum(b.current)) <= 1e-4 * std::abs(test::sum(b.current)) + 1e-6);
}
