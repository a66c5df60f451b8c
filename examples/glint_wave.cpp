// glint-wave: runs WaveSim headless on the GPU from an initial height field, for tools and for
// checking the simulation from outside.
//
//   glint-wave --init IN.exr --steps N --k K [--damping G] [--dt DT]
//              [--boundary reflective|fixed|periodic|absorbing|sponge] [--obstacles MASK.png] [--validate]
//              --out OUT.exr
//
// IN.exr's first channel is the initial height, at rest (h_prev = h); its size is the grid's. Each of
// the N steps is one update of the rule in glint/reference/wave.h with k = (c dt / dx)^2 = K and the
// velocity damped by d = exp(-G * DT) (no accumulator). OUT.exr is the final height, one 32-bit float
// channel of the same size. MASK.png's first channel above one half marks obstacle cells.
#include <glint/headless.h>
#include <glint/io.h>
#include <glint/wave_sim.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "glint_wave_options.h"

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "glint-wave: %s\n", message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  glint::tools::WaveOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseWaveArguments(std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  const std::string& init = options.init;
  const std::string& out = options.out;
  const std::string& obstacles = options.obstacles;
  const std::string& boundary = options.boundary;
  const std::string& deviceName = options.device;
  const uint64_t steps = options.steps;
  const float k = options.k, damping = options.damping;
  const double dt = options.dt;
  const uint32_t spongeWidth = options.spongeWidth;
  const bool quiet = options.quiet;
  const std::map<std::string, glint::WaveBoundary> modes = {{"reflective", glint::WaveBoundary::reflective},
                                                            {"fixed", glint::WaveBoundary::fixed},
                                                            {"periodic", glint::WaveBoundary::periodic},
                                                            {"absorbing", glint::WaveBoundary::absorbing},
                                                            {"sponge", glint::WaveBoundary::sponge}};

  glint::Result<glint::io::FloatImage> initial = glint::io::readImage(init);
  if (!initial) return fail("--init: " + initial.message());
  const uint32_t width = initial->width, height = initial->height;
  std::vector<float> heights(size_t(width) * height);
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x) heights[size_t(y) * width + x] = initial->at(x, y, 0);

  std::vector<uint8_t> mask;
  if (!obstacles.empty()) {
    glint::Result<glint::io::FloatImage> image = glint::io::readImage(obstacles);
    if (!image) return fail("--obstacles: " + image.message());
    if (image->width != width || image->height != height)
      return fail("--obstacles: '" + obstacles + "' is " + std::to_string(image->width) + " x " +
                  std::to_string(image->height) + " but the grid ('" + init + "') is " + std::to_string(width) +
                  " x " + std::to_string(height));
    mask.resize(heights.size());
    for (uint32_t y = 0; y < height; ++y)
      for (uint32_t x = 0; x < width; ++x) mask[size_t(y) * width + x] = image->at(x, y, 0) > 0.5f ? 1 : 0;
  }

  glint::HeadlessDesc deviceDesc;
  deviceDesc.device = deviceName;
  deviceDesc.graphics = false;
  deviceDesc.validation = options.validation;
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(deviceDesc);
  if (!device) return fail(device.message());

  glint::WaveSimDesc desc;
  desc.width = width;
  desc.height = height;
  desc.courantSquared = k;
  desc.stepRate = float(1.0 / dt);
  desc.dampingPerSecond = damping;
  desc.edges = glint::WaveEdges::all(modes.at(boundary));
  desc.spongeWidth = spongeWidth;
  desc.framesInFlight = 1;  // each chunk of steps is submitted and waited for
  desc.maxDropsPerFrame = 0;
  desc.maxBodies = 0;
  glint::Result<glint::WaveSim> sim = glint::WaveSim::create(device->context(), desc);
  if (!sim) return fail(sim.message());
  if (glint::Status status = sim->setState(heights); !status) return fail("--init: " + status.message());
  if (!mask.empty())
    if (glint::Status status = sim->setObstacles(mask); !status) return fail("--obstacles: " + status.message());

  // Chunks of steps per command buffer keep each submit short and let the progress line move.
  const uint64_t chunk = 2000;
  const bool progress = !quiet && steps > chunk && isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  uint64_t done = 0;
  do {
    const uint32_t count = uint32_t(std::min(chunk, steps - done));
    glint::Status status = device->submit([&](VkCommandBuffer cmd) { sim->recordSteps(cmd, count); });
    if (!status) return fail(status.message());
    done += count;
    if (progress) std::fprintf(stderr, "\rglint-wave: %llu / %llu steps", (unsigned long long)done, (unsigned long long)steps);
  } while (done < steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (progress) std::fprintf(stderr, "\n");

  const glint::WaveStateImages state = sim->stateImages();
  glint::ImageRegion region;
  region.image = state.current;
  region.format = state.format;
  region.width = width;
  region.height = height;
  region.state = state.state;
  glint::Result<std::vector<float>> values = device->readImageFloats(region);
  if (!values) return fail(values.message());
  if (const uint32_t messages = device->validationMessageCount(); messages > 0)
    return fail(std::to_string(messages) + " validation message(s), the last: " + device->lastValidationMessage());
  glint::io::FloatImage result{width, height, 1, std::move(values).value()};
  if (glint::Status status = glint::io::writeImage(out, result); !status) return fail("--out: " + status.message());

  if (!quiet) {
    // Wall clock over the submits, so it includes the first one's uploads and, on lavapipe, the
    // pipelines' compilation at first use: glint-bench times the steps themselves.
    std::printf("glint-wave: %llu steps of %u x %u (k = %g, d = %.9g, %s edges) in %.1f ms on %s", (unsigned long long)steps,
                width, height, sim->courantSquared(), sim->dampingPerStep(), boundary.c_str(), seconds * 1000,
                device->deviceName().c_str());
    if (steps > 0) std::printf(" (%.2f ms per 1000 steps, wall clock, set-up included)", seconds * 1e6 / double(steps));
    std::printf("\n");
    if (sim->nonFiniteCellsWhenIdle() > 0)
      std::printf("glint-wave: %u non-finite cells were reset to 0\n", sim->nonFiniteCellsWhenIdle());
  }
  return 0;
}
