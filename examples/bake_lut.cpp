// glint-bake lut: bakes the Toksvig specular lookup table on the GPU (SpecularLutBaker), writes it as one
// subimage per exponent (one channel, 32-bit float, whatever the GPU format) and prints the error of its
// bilinear lookup against the analytic function, measured on the texels the GPU stored.
#include <glint/headless.h>
#include <glint/io.h>
#include <glint/reference.h>
#include <glint/specular_lut.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bake_commands.h"
#include "bake_timestamps.h"

namespace {

using LutOptions = glint::tools::BakeLutOptions;

[[noreturn]] void fail(const std::string& message, int code = 1) { throw glint::bake::Failure{message, code}; }

}  // namespace

namespace glint::bake {

void runLut(const LutOptions& options) {
  const std::vector<float>& exponents = options.exponents;
  glint::SpecularLutDesc desc;
  desc.exponents = exponents;
  // The parser has checked the names and the size's lower bound (glint_bake_options.cpp).
  desc.format = options.format == "r32f" ? VK_FORMAT_R32_SFLOAT : VK_FORMAT_R16_SFLOAT;
  desc.layout = options.layout == "seed" ? glint::SpecularLutLayout::seed : glint::SpecularLutLayout::warped;
  desc.width = desc.height = options.size;
  desc.finalState = glint::kTransferSource;

  glint::HeadlessDesc headlessDesc;
  headlessDesc.device = options.device;
  headlessDesc.validation = options.validation;
  headlessDesc.graphics = false;
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(headlessDesc);
  if (!device) fail(device.message());
  const uint32_t maxSize = device->context().limits().maxImageDimension2D;
  if (options.size > maxSize)
    fail("--size " + std::to_string(options.size) + ": must be 2.." + std::to_string(maxSize) +
             " (this device's maxImageDimension2D)",
         2);

  glint::Result<glint::SpecularLutBaker> baker = glint::SpecularLutBaker::create(device->context(), desc);
  if (!baker) fail(baker.message());
  std::printf("baking %zu layer(s) of %u x %u, %s layout, %s, on %s\n", exponents.size(), desc.width, desc.height,
              glint::toString(desc.layout), options.format.c_str(), device->deviceName().c_str());
  std::fflush(stdout);
  const glint::bake::Timestamps timestamps(device.value(), 3);
  const auto start = std::chrono::steady_clock::now();
  // Baked twice: the first bake also pays for the driver's shader compilation at first dispatch (lavapipe),
  // the second is the bake alone. Both write the same table.
  glint::Status submitted = device->submit([&](VkCommandBuffer cmd) {
    timestamps.reset(cmd);
    timestamps.mark(cmd, 0);
    baker->record(cmd);
    timestamps.mark(cmd, 1);
    baker->record(cmd);
    timestamps.mark(cmd, 2);
  });
  if (!submitted) fail(submitted.message());
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double firstMs = timestamps.milliseconds(0);
  const double againMs = timestamps.milliseconds(1);
  if (firstMs >= 0)
    std::printf("GPU bake: %.3f ms (timestamps; the first bake, with shader compilation: %.3f ms)\n", againMs, firstMs);
  else
    std::printf("GPU bake: two bakes in %.1f ms submit to finish (no timestamps: %s)\n", wallMs,
                timestamps.available() ? "vkGetQueryPoolResults failed" : timestamps.whyUnavailable().c_str());

  // Fewer error samples per texel interval on big tables, so the measurement stays within seconds.
  const uint32_t subdivisions = std::max(1u, std::min(8u, 1016u / (options.size - 1)));
  std::vector<glint::io::FloatImage> images;
  for (uint32_t layer = 0; layer < exponents.size(); ++layer) {
    glint::ImageRegion region;
    region.image = baker->image();
    region.format = desc.format;
    region.width = desc.width;
    region.height = desc.height;
    region.arrayLayer = layer;
    region.state = desc.finalState;
    glint::Result<std::vector<float>> values = device->readImageFloats(region);
    if (!values) fail(values.message());
    glint::io::FloatImage image{desc.width, desc.height, 1, std::move(values).value()};
    const glint::reference::LookupError error = glint::reference::measureLookupError(
        desc.layout, image.pixels, desc.width, desc.height, exponents[layer], subdivisions);
    std::printf("s = %g: lookup error max %.3e (at Na.H = %.6g, Na.Na = %.6g), RMS %.3e, over %llu samples\n",
                exponents[layer], error.maxError, error.maxAtNDotH, error.maxAtNDotN, error.rmsError,
                static_cast<unsigned long long>(error.samples));
    std::fflush(stdout);
    images.push_back(std::move(image));
  }
  // Rows top to bottom in the file are the table's rows j = 0.. (b = 0 first), as the GPU stores them.
  const std::string channel = "Y";
  glint::Status written = glint::io::writeSubimages(options.out, images, std::span(&channel, 1));
  if (!written) fail(written.message());
  std::printf("wrote %s (%zu subimage(s))\n", options.out.c_str(), images.size());
}

}  // namespace glint::bake
