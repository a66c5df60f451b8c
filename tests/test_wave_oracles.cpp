// WaveSim against facts that do not come from glint's own code: the exact discrete dispersion of a
// standing wave (the period the 5-point Verlet scheme gives a mode, below), conservation of the mean
// level, long-run stability at k = 0.49, the reflection of an absorbing edge, and obstacle cells that
// stay at zero.
#include <glint/wave_sim.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "gpu.h"
#include "wave_test_support.h"

using namespace glint;

namespace {

constexpr double kPi = std::numbers::pi;

WaveSim createSim(const WaveSimDesc& desc) {
  Result<WaveSim> created = WaveSim::create(test::context(), desc);
  if (!created) FAIL("WaveSim::create: " << created.message());
  return std::move(created).value();
}

// Many steps per submit: recording is what costs under validation, not the dispatches.
void runSteps(WaveSim& sim, uint64_t total, uint32_t perSubmit = 5000) {
  while (total > 0) {
    const uint32_t count = uint32_t(std::min<uint64_t>(total, perSubmit));
    GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, count); }));
    total -= count;
  }
}

struct StandingWave {
  const char* name;
  WaveBoundary boundary;
  uint32_t m, n;
};

// One axis's eigenmode and its wave number (radians per cell) for the boundary's ghost rule.
double mode(WaveBoundary boundary, uint32_t index, uint32_t size, uint32_t cell, double& waveNumber) {
  switch (boundary) {
    case WaveBoundary::fixed:  // ghosts at -1 and size are 0
      waveNumber = kPi * index / (size + 1);
      return std::sin(waveNumber * (cell + 1));
    case WaveBoundary::periodic:
      waveNumber = 2 * kPi * index / size;
      return std::cos(waveNumber * cell + 0.3);
    default:  // reflective: mirror ghosts, cell-centred cosines
      waveNumber = kPi * index / size;
      return std::cos(waveNumber * (cell + 0.5));
  }
}

}  // namespace

TEST_CASE("a standing wave keeps its exact discrete period and amplitude over many periods", "[wave][oracle]") {
  test::GpuTest gpu;
  const StandingWave cases[] = {{"reflective", WaveBoundary::reflective, 3, 2},
                                {"fixed", WaveBoundary::fixed, 2, 3},
                                {"periodic", WaveBoundary::periodic, 2, 1}};
  for (const StandingWave& c : cases) {
    INFO(c.name);
    WaveSimDesc desc;
    desc.width = 48;
    desc.height = 40;
    desc.courantSquared = 0.4f;
    desc.edges = WaveEdges::all(c.boundary);
    WaveSim sim = createSim(desc);
    REQUIRE(sim.courantSquared() == desc.courantSquared);  // as given, not derived
    const double k = desc.courantSquared;  // the float the GPU uses, widened
    double a = 0, b = 0;
    std::vector<double> shape(size_t(desc.width) * desc.height);
    for (uint32_t y = 0; y < desc.height; ++y)
      for (uint32_t x = 0; x < desc.width; ++x)
        shape[size_t(y) * desc.width + x] = mode(c.boundary, c.m, desc.width, x, a) * mode(c.boundary, c.n, desc.height, y, b);
    // The scheme's exact dispersion: lambda = 4k (sin^2(a/2) + sin^2(b/2)), cos(theta) = 1 - lambda/2.
    const double lambda = 4 * k * (std::pow(std::sin(a / 2), 2) + std::pow(std::sin(b / 2), 2));
    const double theta = std::acos(1 - lambda / 2);
    const double period = 2 * kPi / theta;
    // h^n = cos(n theta) shape exactly, from h^0 = shape and h^-1 = cos(theta) shape.
    std::vector<float> h(shape.size()), hp(shape.size());
    for (size_t i = 0; i < shape.size(); ++i) {
      h[i] = float(shape[i]);
      hp[i] = float(std::cos(theta) * shape[i]);
    }
    GLINT_REQUIRE_OK(sim.setState(h, hp));
    double norm = 0;
    for (double s : shape) norm += s * s;

    const uint32_t checkpoint = 1000, checkpoints = 4;
    double worstPhase = 0, worstAmplitude = 0, worstResidual = 0, measuredPeriod = 0;
    for (uint32_t i = 1; i <= checkpoints; ++i) {
      runSteps(sim, checkpoint);
      const test::HeightField field = test::readState(sim);
      double p = 0, q = 0;
      for (size_t j = 0; j < shape.size(); ++j) {
        p += field.current[j] * shape[j];
        q += field.previous[j] * shape[j];
      }
      p /= norm;
      q /= norm;
      double residual = 0;
      for (size_t j = 0; j < shape.size(); ++j) residual = std::max(residual, std::abs(field.current[j] - p * shape[j]));
      // p = cos(N theta), q = cos((N - 1) theta): recover sin(N theta) and the phase.
      const double steps = double(i) * checkpoint;
      const double s = (q - p * std::cos(theta)) / std::sin(theta);
      const double expected = steps * theta;
      const double measured = expected + std::remainder(std::atan2(s, p) - expected, 2 * kPi);
      worstPhase = std::max(worstPhase, std::abs(measured - expected));
      worstAmplitude = std::max(worstAmplitude, std::abs(std::hypot(p, s) - 1));
      worstResidual = std::max(worstResidual, residual);
      measuredPeriod = 2 * kPi * steps / measured;
    }
    const double periods = checkpoint * checkpoints / period;
    std::printf("standing wave (%s, mode %u,%u, k = %.2f): period %.6f steps exact, %.6f measured over %.0f periods "
                "(relative error %.2g); amplitude error %.2g; other modes %.2g\n",
                c.name, c.m, c.n, k, period, measuredPeriod, periods, std::abs(measuredPeriod / period - 1),
                worstAmplitude, worstResidual);
    CHECK(periods > 50);
    CHECK(std::abs(measuredPeriod / period - 1) < 1e-5);
    CHECK(worstPhase < 1e-2);  // radians, after thousands of steps
    CHECK(worstAmplitude < 1e-4);
    CHECK(worstResidual < 1e-4);
  }
}

TEST_CASE("with reflective or periodic edges the sum of heights stays constant, damped or not", "[wave][oracle]") {
  test::GpuTest gpu;
  for (WaveBoundary boundary : {WaveBoundary::reflective, WaveBoundary::periodic}) {
    for (float damping : {0.0f, 3.0f}) {
      WaveSimDesc desc;
      desc.width = 64;
      desc.height = 48;
      desc.courantSquared = 0.45f;
      desc.dampingPerSecond = damping;  // 3 per second at 60 Hz: d = 0.951 per step
      desc.edges = WaveEdges::all(boundary);
      WaveSim sim = createSim(desc);
      std::vector<float> h = test::randomField(desc.width, desc.height, 11, 1.0f);
      for (float& v : h) v += 0.25f;  // a mean level that a leaky scheme would drain
      GLINT_REQUIRE_OK(sim.setState(h));
      double magnitude = 0;
      for (float v : h) magnitude += std::abs(v);
      const double before = test::sum(h);
      runSteps(sim, 1000);
      const test::HeightField field = test::readState(sim);
      const double after = test::sum(field.current);
      std::printf("sum of heights (%s, damping %g/s) over 1000 steps: %.9g -> %.9g (relative change %.2g)\n",
                  toString(boundary), damping, before, after, std::abs(after - before) / magnitude);
      // Exact in exact arithmetic; float32 rounding makes the sum random-walk (the same loop in double
      // drifts 1e-13, in float about 1e-5 of sum |h| per 1000 undamped steps). A scheme that leaks the
      // mean level (damping the height, a wrong ghost cell) is off by orders of magnitude more.
      CHECK(std::abs(after - before) <= (damping > 0 ? 1e-5 : 1e-4) * magnitude);
      if (damping > 0) CHECK(test::maxAbs(field.current) < 0.5);  // the waves did die down around the mean
    }
  }
}

TEST_CASE("at k = 0.49 nothing grows over 100,000 steps", "[wave][oracle]") {
  test::GpuTest gpu;
  struct Case {
    const char* name;
    WaveEdges edges;
  };
  // One run covers three modes at once (each 100,000-step run costs seconds on lavapipe).
  const Case cases[] = {{"fixed xMin, reflective xMax, periodic y",
                         {WaveBoundary::fixed, WaveBoundary::reflective, WaveBoundary::periodic, WaveBoundary::periodic}}};
  for (const Case& c : cases) {
    WaveSimDesc desc;
    desc.width = 16;
    desc.height = 12;
    desc.courantSquared = 0.49f;
    desc.edges = c.edges;
    WaveSim sim = createSim(desc);
    // Cell noise excites every mode, the checkerboard (the first to go unstable) included.
    std::vector<float> h = test::randomField(desc.width, desc.height, 3, 1.0f, 1.0f);
    for (uint32_t y = 0; y < desc.height; ++y)
      for (uint32_t x = 0; x < desc.width; ++x) h[y * desc.width + x] += ((x + y) % 2 ? 0.5f : -0.5f);
    GLINT_REQUIRE_OK(sim.setState(h));
    const test::HeightField start{h, h};
    const double energyBefore = test::discreteEnergy(start, desc.width, desc.height, sim.courantSquared(), c.edges);
    const double peakBefore = test::maxAbs(h);
    // The energy is conserved by the scheme (any unstable mode would make it grow exponentially, and
    // k = 1/2's double root linearly); the height's peak, sampled every 2,000 steps, may wander as
    // waves interfere but must not trend upwards.
    double firstPeak = 0, lastPeak = 0, worstEnergy = 0;
    for (int chunk = 0; chunk < 50; ++chunk) {
      runSteps(sim, 2000, 2000);
      const test::HeightField field = test::readState(sim);
      const double energy = test::discreteEnergy(field, desc.width, desc.height, sim.courantSquared(), c.edges);
      worstEnergy = std::max(worstEnergy, std::abs(energy / energyBefore - 1));
      if (chunk < 10) firstPeak = std::max(firstPeak, test::maxAbs(field.current));
      if (chunk >= 40) lastPeak = std::max(lastPeak, test::maxAbs(field.current));
    }
    std::printf("k = 0.49, %s, 100000 steps: energy within %.2g of its start; max |h| %.3g at the start, %.3g in "
                "the first 20000 steps, %.3g in the last 20000\n",
                c.name, worstEnergy, peakBefore, firstPeak, lastPeak);
    CHECK(sim.stepsRecorded() == 100000);
    CHECK(worstEnergy < 1e-3);
    CHECK(lastPeak < 1.5 * firstPeak);
  }
}

TEST_CASE("an absorbing edge reflects under 5% of a pulse's energy at normal incidence", "[wave][oracle]") {
  test::GpuTest gpu;
  const uint32_t width = 256, height = 8;
  const float k = 0.25f;
  const double courant = std::sqrt(double(k));
  // A Gaussian pulse at the centre travelling towards -x: h(x, t) = f(x + C t), so h^-1(x) = f(x - C).
  std::vector<float> h(width * height), hp(width * height);
  const double centre = width / 2.0, sigma = 6.0;
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) {
      const double u = x + 0.5 - centre;
      h[y * width + x] = float(std::exp(-std::pow(u / sigma, 2)));
      hp[y * width + x] = float(std::exp(-std::pow((u - courant) / sigma, 2)));
    }
  // The pulse reaches the edge after 128 / C = 256 steps; after 380 it is 62 cells back inside, clear of it.
  const uint32_t steps = 380;
  double reflected[3] = {};
  const WaveBoundary modes[] = {WaveBoundary::reflective, WaveBoundary::absorbing, WaveBoundary::sponge};
  for (int i = 0; i < 3; ++i) {
    WaveSimDesc desc;
    desc.width = width;
    desc.height = height;
    desc.courantSquared = k;
    desc.edges = {modes[i], modes[i], WaveBoundary::periodic, WaveBoundary::periodic};
    desc.spongeWidth = 24;
    desc.spongeStrength = 0.2f;
    WaveSim sim = createSim(desc);
    GLINT_REQUIRE_OK(sim.setState(h, hp));
    const double before = test::discreteEnergy({h, hp}, width, height, k, desc.edges);
    runSteps(sim, steps);
    const test::HeightField field = test::readState(sim);
    // Only the interior away from the edges and the sponge bands: what came back.
    test::HeightField inside = field;
    for (uint32_t y = 0; y < height; ++y)
      for (uint32_t x = 0; x < width; ++x)
        if (x < 30 || x >= width - 30) inside.current[y * width + x] = inside.previous[y * width + x] = 0;
    reflected[i] = test::discreteEnergy(inside, width, height, k, desc.edges) / before;
    std::printf("pulse at normal incidence, %s edge: %.4f%% of the energy came back\n", toString(modes[i]),
                100 * reflected[i]);
  }
  CHECK(reflected[0] > 0.999);
  CHECK(reflected[0] < 1.001);
  CHECK(reflected[1] < 0.05);
  CHECK(reflected[2] < 0.05);
}

TEST_CASE("obstacle cells stay at zero while waves break on them", "[wave][oracle]") {
  test::GpuTest gpu;
  WaveSimDesc desc;
  desc.width = 64;
  desc.height = 48;
  desc.courantSquared = 0.4f;
  WaveSim sim = createSim(desc);
  std::vector<uint8_t> mask(desc.width * desc.height, 0);
  for (uint32_t y = 20; y < 28; ++y)
    for (uint32_t x = 30; x < 34; ++x) mask[y * desc.width + x] = 1;
  GLINT_REQUIRE_OK(sim.setObstacles(mask));
  std::vector<float> h = test::randomField(desc.width, desc.height, 5, 1.0f);  // water over the rock too
  GLINT_REQUIRE_OK(sim.setState(h));
  double nearRock = 0;
  for (int round = 0; round < 5; ++round) {
    GLINT_REQUIRE_OK(sim.addDrop({20.0f, 24.0f, 4.0f, 0.5f}));
    GLINT_REQUIRE_OK(sim.addDrop({31.5f, 24.0f, 6.0f, 0.5f}));  // lands on the rock: only its rim counts
    runSteps(sim, 200);
    const test::HeightField field = test::readState(sim);
    for (size_t i = 0; i < mask.size(); ++i)
      if (mask[i] != 0) REQUIRE(field.current[i] == 0.0f);
    nearRock = std::max(nearRock, double(std::abs(field.current[24 * desc.width + 29])));
  }
  CHECK(nearRock > 1e-3);  // the water next to the rock does move

  // Moved at run time: the new rock is at zero from the very next record, even one with no step.
  std::vector<uint8_t> moved(mask.size(), 0);
  for (uint32_t y = 5; y < 9; ++y)
    for (uint32_t x = 5; x < 60; ++x) moved[y * desc.width + x] = 1;
  GLINT_REQUIRE_OK(sim.setObstacles(moved));
  GLINT_REQUIRE_OK(test::device().submit([&](VkCommandBuffer cmd) { sim.recordSteps(cmd, 0); }));
  test::HeightField field = test::readState(sim);
  for (size_t i = 0; i < moved.size(); ++i)
    if (moved[i] != 0) REQUIRE(field.current[i] == 0.0f);
  runSteps(sim, 300);
  field = test::readState(sim);
  for (size_t i = 0; i < moved.size(); ++i)
    if (moved[i] != 0) REQUIRE(field.current[i] == 0.0f);
  CHECK(std::abs(field.current[24 * desc.width + 31]) > 0);  // the old rock is water again
}
