// The soak (label soak, hidden from the quick suite): a million WaveSim steps on a 128 x 128 pond with
// rain, a boat and obstacles. Every value must stay finite (WaveSim's own guard counts any cell it finds
// non-finite, and every checkpoint reads the whole state back) and the mean level must stay within a
// bound derived from how the pond is disturbed:
//
// - The scheme moves the total volume S = sum h only through its mean velocity: with reflective edges
//   sum(h_new) = S + d (S - S_prev), so S - S_prev shrinks by d < 1 each step and S settles. Obstacle
//   cells, held at 0, are the one exchange: each step moves k h_i through each face between an open
//   cell i and an obstacle. That exchange has no preferred sign; it can only return volume that is in
//   flight in the waves.
// - Every disturbance nets zero volume: rain falls in pairs, a drop and a dent of the same radius and
//   opposite amplitude centred at the same sub-cell offset (so their discrete volumes are equal to the
//   last bit), all in open water. The boat, pressed in at its first pose, holds its own volume down
//   (added back below: depth * pi * halfLength * halfWidth / 3, which its discrete footprint matches
//   to a few per cent, 6e-7 of the mean here); its moves conserve volume exactly while its footprints
//   stay in open water, which its path does.
// So the mean level can only be moved by the volume the obstacles take out of the waves in flight, and
// at most all of it: bound = (drops landed within one damping time, 1 / gamma) * (one drop's volume)
// / (open cells). With the numbers below (4 pairs per 125-step frame, gamma = 0.5 / s at 60 steps/s:
// 8 drops within 120 steps, each holding 0.189 over 15,203 open cells) that is 9.9e-5 height units. Runs
// measured 3.7e-5 at worst over ten checkpoints (.ci/README.md); a drift of 1e-10 per
// step, a leak of the guard or a volume error in the boat's moves would each break the bound.
// 1,000 steps per command buffer, up to 8 a dispatch (a 125-step frame is 16 dispatches): on lavapipe
// the blocked register strips, bit-equal to one step a dispatch in every set-up there
// (test_wave_blocking.cpp), and its fastest path. 50,000 steps took
// 9.8 s here against 19.5 s at one step a dispatch (a slow state of the machine); the one-step pass has
// its own long run (test_wave_oracles.cpp: 100,000 steps at k = 0.49). The soak now also runs the
// blocked kernel's non-finite guard a million steps long.
#include <glint/wave_sim.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "gpu.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

constexpr uint32_t kSize = 128;
constexpr uint64_t kTotalSteps = 1'000'000;
constexpr uint32_t kFramesInFlight = 8;      // frames recorded into one command buffer (one per slot)
constexpr uint32_t kStepsPerFrame = 125;     // 1,000 steps per command buffer
constexpr uint32_t kPairsPerFrame = 4;
constexpr float kDropRadius = 3.0f;
constexpr float kDropAmplitude = 0.02f;
constexpr float kDamping = 0.5f;             // per second
constexpr uint32_t kCheckEvery = 100;        // command buffers between checkpoints (100,000 steps)

// Rocks and a shore strip; the rain and the boat keep clear of them.
std::vector<uint8_t> pondObstacles() {
  std::vector<uint8_t> mask(size_t(kSize) * kSize, 0);
  auto rock = [&](float cx, float cy, float r) {
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x)
        if (std::hypot(float(x) + 0.5f - cx, float(y) + 0.5f - cy) < r) mask[size_t(y) * kSize + x] = 1;
  };
  rock(96.0f, 32.0f, 9.0f);
  rock(30.0f, 100.0f, 6.0f);
  rock(100.0f, 100.0f, 4.0f);
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < 6; ++x) mask[size_t(y) * kSize + x] = 1;  // the shore along x = 0
  return mask;
}

// A deterministic generator (the soak must be the same run every time).
struct Lcg {
  uint64_t state = 0x9e3779b97f4a7c15ull;
  float next() {  // [0, 1)
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return float(state >> 40) / float(1ull << 24);
  }
};

// A rain position in open water: away from the obstacles, the edges and the boat's circle.
WaveDrop rainDrop(Lcg& random, const std::vector<uint8_t>& mask, float amplitude) {
  for (;;) {
    const float x = 10.0f + std::floor(random.next() * 110.0f) + 0.5f;
    const float y = 5.0f + std::floor(random.next() * 118.0f) + 0.5f;
    bool clear = std::fabs(std::hypot(x - 60.0f, y - 60.0f) - 25.0f) > 10.0f;  // the boat's circle
    for (int dy = -5; dy <= 5 && clear; ++dy)
      for (int dx = -5; dx <= 5 && clear; ++dx) {
        const int cx = int(x) + dx, cy = int(y) + dy;
        clear = cx >= 0 && cy >= 0 && cx < int(kSize) && cy < int(kSize) && mask[size_t(cy) * kSize + size_t(cx)] == 0;
      }
    if (clear) return {x, y, kDropRadius, amplitude};
  }
}

// One drop's volume as the grid holds it: the bump sampled at cell centres.
double dropVolume() {
  double volume = 0.0;
  for (int y = -4; y <= 4; ++y)
    for (int x = -4; x <= 4; ++x) {
      const double r = std::hypot(double(x), double(y)) / kDropRadius;
      if (r < 1.0) volume += kDropAmplitude * (1.0 - r * r) * (1.0 - r * r);
    }
  return volume;
}

}  // namespace

TEST_CASE("a million WaveSim steps with rain, a boat and obstacles stay finite, the mean level bounded",
          "[.soak][wave]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = kSize;
  desc.height = kSize;
  desc.dampingPerSecond = kDamping;
  desc.maxDropsPerFrame = 2 * kPairsPerFrame;
  desc.maxBodies = 1;
  desc.framesInFlight = kFramesInFlight;
  desc.substepsPerDispatch = kWaveMaxSubstepsPerDispatch;
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  GLINT_REQUIRE_OK(created);
  WaveSim& sim = created.value();
  const std::vector<uint8_t> mask = pondObstacles();
  GLINT_REQUIRE_OK(sim.setObstacles(mask));
  size_t openCells = 0;
  for (uint8_t cell : mask) openCells += cell == 0 ? 1 : 0;

  const double stepsPerDampingTime = sim.stepRate() / kDamping;
  const double dropsInFlight = 2.0 * kPairsPerFrame * std::ceil(stepsPerDampingTime / kStepsPerFrame);
  const double bound = dropsInFlight * dropVolume() / double(openCells);
  std::printf("soak: k = %.4f, d = %.6f per step; one drop holds %.4f; mean-level bound %.3g\n",
              sim.courantSquared(), sim.dampingPerStep(), dropVolume(), bound);

  constexpr float kBoatHalfLength = 5.0f, kBoatHalfWidth = 2.0f, kBoatDepth = 0.03f;
  const double kBoatVolume = kBoatDepth * 3.14159265358979 * kBoatHalfLength * kBoatHalfWidth / 3.0;
  Lcg random;
  uint64_t frame = 0;
  double worstMean = 0.0, largest = 0.0;
  const uint64_t commandBuffers = kTotalSteps / (uint64_t(kFramesInFlight) * kStepsPerFrame);
  for (uint64_t buffer = 1; buffer <= commandBuffers; ++buffer) {
    Status queued;
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) {
      for (uint32_t f = 0; f < kFramesInFlight; ++f, ++frame) {
        for (uint32_t pair = 0; pair < kPairsPerFrame && queued.ok(); ++pair) {
          const WaveDrop dent = rainDrop(random, mask, -kDropAmplitude);
          const WaveDrop bump = rainDrop(random, mask, kDropAmplitude);
          queued = sim.addDrop(dent);
          if (queued.ok()) queued = sim.addDrop(bump);
        }
        const float angle = 0.05f * float(frame);
        const WaveBody boat{60.0f + 25.0f * std::cos(angle), 60.0f + 25.0f * std::sin(angle), angle + 1.5708f,
                            kBoatHalfLength, kBoatHalfWidth, kBoatDepth};
        if (queued.ok()) queued = sim.setBody(0, boat);
        sim.recordSteps(cmd, kStepsPerFrame);
      }
    }));
    GLINT_REQUIRE_OK(queued);
    if (buffer % kCheckEvery != 0 && buffer != commandBuffers) continue;
    const test::HeightField field = test::readState(sim);
    double sum = 0.0;
    size_t nonFinite = 0;
    for (float h : field.current) {
      if (!std::isfinite(h)) ++nonFinite;
      else sum += h, largest = std::max(largest, double(std::fabs(h)));
    }
    const double mean = (sum + kBoatVolume) / double(openCells);
    worstMean = std::max(worstMean, std::fabs(mean));
    std::printf("soak: %llu steps, mean level %.3g, max |h| %.3g, non-finite cells %u (guard), %zu (read back)\n",
                static_cast<unsigned long long>(sim.stepsRecorded()), mean, largest, sim.nonFiniteCellsWhenIdle(),
                nonFinite);
    REQUIRE(nonFinite == 0);
    REQUIRE(sim.nonFiniteCellsWhenIdle() == 0);
    REQUIRE(std::fabs(mean) <= bound);
  }
  CHECK(sim.stepsRecorded() == kTotalSteps);
  CHECK(largest > 0.05 * kDropAmplitude);  // the rain really fell (measured: 0.0039 at the checkpoints)
  std::printf("soak: worst |mean level| %.3g of a bound %.3g\n", worstMean, bound);
}
