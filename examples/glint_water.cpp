// glint-water: the headless water demo. A pond simulated by glint::WaveSim (rain, a boat leaving a
// wake, rocks and banks as obstacles) and drawn the way an engine would: the water plane displaced in
// its vertex shader by the published surface, with reflection, refraction, Fresnel and caustics.
// Writes PNG frames and prints the GPU time of each stage per frame.
#include <glint/headless.h>
#include <glint/io.h>

#include "glint_water_options.h"
#include "tool_output.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <vector>

#include <unistd.h>

#include "water/frame_timer.h"
#include "water/pond_frame.h"
#include "water/pond_renderer.h"
#include "water/pond_simulation.h"

namespace {

using glint::tools::median;
using pond::check;

// Per frame in flight: a command buffer, a fence, and a buffer the finished frame is copied into when
// it is one the program writes out (the only read-back, and it happens frames later).
struct Slot : pond::FrameSlot {
  pond::GpuBuffer pixels;
  std::optional<uint32_t> pendingFrame;  // the frame whose pixels are on their way into `pixels`
};

}  // namespace

int main(int argc, char** argv) {
  glint::tools::WaterOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseWaterArguments(std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  const uint32_t width = options.width, height = options.height, frames = options.frames, every = options.every,
                 grid = options.grid;
  const std::string out = options.out, device = options.device;
  const bool validation = options.validation, noBoat = options.noBoat, noRain = options.noRain;

  try {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw std::runtime_error("cannot create the output directory '" + out + "': " + ec.message());

    glint::HeadlessDesc desc;
    desc.validation = validation;
    desc.device = device;
    glint::Result<glint::HeadlessDevice> created = glint::HeadlessDevice::create(desc);
    if (!created) throw std::runtime_error(created.message());
    glint::HeadlessDevice& gpu = created.value();
    VkDevice vkDevice = gpu.device();
    std::printf("glint-water: %s, %u x %u, %u frames, grid %u x %u\n", gpu.driverInfo().c_str(), width, height,
                frames, grid, grid);

    constexpr uint32_t kFramesInFlight = 2;
    pond::PondSimulationDesc simulationDesc;
    simulationDesc.gridSize = grid;
    simulationDesc.framesInFlight = kFramesInFlight;
    simulationDesc.rain = !noRain;
    simulationDesc.boat = !noBoat;
    pond::PondSimulation simulation(gpu.context(), simulationDesc);
    pond::PondRendererDesc rendererDesc;
    rendererDesc.extent = {width, height};
    rendererDesc.framesInFlight = kFramesInFlight;
    rendererDesc.surfaceView = simulation.surface().view;
    rendererDesc.surfaceSampler = simulation.surface().sampler;
    rendererDesc.waterGridSize = grid;
    pond::PondRenderer renderer(gpu, rendererDesc);
    pond::FrameTimer timer(gpu, kFramesInFlight);
    pond::GpuObjects objects(gpu.physicalDevice(), vkDevice);
    pond::GpuImage color = objects.createImage(rendererDesc.colorFormat, rendererDesc.extent,
                                               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);

    std::vector<Slot> slots(kFramesInFlight);
    for (Slot& slot : slots) {
      static_cast<pond::FrameSlot&>(slot) = pond::createFrameSlot(vkDevice, gpu.queueFamilyIndex());
      slot.pixels = objects.createBuffer(VkDeviceSize(width) * height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    }

    std::vector<std::string> written;
    auto writePending = [&](Slot& slot) {
      if (!slot.pendingFrame) return;
      glint::io::FloatImage image{width, height, 3, {}};
      image.pixels.resize(size_t(width) * height * 3);
      const auto* rgba = static_cast<const uint8_t*>(slot.pixels.mapped);
      for (size_t i = 0; i < size_t(width) * height; ++i)
        for (int c = 0; c < 3; ++c) image.pixels[i * 3 + c] = float(rgba[i * 4 + c]) / 255.0f;
      char name[64];
      std::snprintf(name, sizeof(name), "frame_%04u.png", *slot.pendingFrame);
      const std::string path = (std::filesystem::path(out) / name).string();
      glint::Status status = glint::io::writeImage(path, image);
      if (!status) throw std::runtime_error(status.message());
      written.push_back(path);
      slot.pendingFrame.reset();
    };

    std::vector<double> simulationMs, publishMs, drawMs;
    uint64_t steps = 0;
    const float frameSeconds = 1.0f / 60.0f;
    const pond::IdleOnExit idle(vkDevice);  // an exception below leaves frames in flight
    for (uint32_t frame = 0; frame < frames; ++frame) {
      const uint32_t index = frame % kFramesInFlight;
      Slot& slot = slots[index];
      pond::waitForSlot(vkDevice, slot);
      if (const pond::StageTimes times = timer.collect(index); times.valid) {
        simulationMs.push_back(times.simulation);
        publishMs.push_back(times.publish);
        drawMs.push_back(times.draw);
      }
      writePending(slot);

      const float seconds = float(frame + 1) * frameSeconds;
      pond::beginFrame(vkDevice, slot);
      // The previous frame's draw and copy of the colour target come first.
      const pond::FrameTarget target{color.image, color.view,
                                     VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT};
      steps += pond::recordFrame(slot.cmd, index, simulation, renderer, timer, frameSeconds, seconds, {}, target);

      const bool writeThis = (frame + 1) % every == 0 || frame + 1 == frames;
      if (writeThis) {
        pond::imageBarrier(slot.cmd, color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                           VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                           VK_ACCESS_2_TRANSFER_READ_BIT);
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {width, height, 1};
        vkCmdCopyImageToBuffer(slot.cmd, color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, slot.pixels.buffer, 1, &copy);
        VkMemoryBarrier2 toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
        toHost.srcStageMask = VK_PIPELINE_STAGE_2_COPY_BIT;
        toHost.srcAccessMask = VK_ACCESS_2_TRANSFER_WRITE_BIT;
        toHost.dstStageMask = VK_PIPELINE_STAGE_2_HOST_BIT;
        toHost.dstAccessMask = VK_ACCESS_2_HOST_READ_BIT;
        VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
        dependency.memoryBarrierCount = 1;
        dependency.pMemoryBarriers = &toHost;
        vkCmdPipelineBarrier2(slot.cmd, &dependency);
        slot.pendingFrame = frame + 1;
      }
      pond::submitFrame(gpu.queue(), slot);
      // Progress: a line that rewrites itself on a terminal, a line per tenth of the run in a log.
      const bool terminal = isatty(STDOUT_FILENO) != 0;
      if (terminal || (frame + 1) % std::max(frames / 10, 1u) == 0 || frame + 1 == frames) {
        std::printf("%sframe %u/%u", terminal ? "\r" : "", frame + 1, frames);
        if (!simulationMs.empty())
          std::printf("  (GPU: simulation %.3f ms, publish %.3f ms, draw %.1f ms)", simulationMs.back(),
                      publishMs.back(), drawMs.back());
        std::printf(terminal ? "   " : "\n");
        std::fflush(stdout);
      }
    }
    check(vkDeviceWaitIdle(vkDevice), "vkDeviceWaitIdle");
    if (isatty(STDOUT_FILENO)) std::printf("\n");
    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
      const uint32_t index = (frames + i) % kFramesInFlight;  // oldest first
      if (const pond::StageTimes times = timer.collect(index); times.valid) {
        simulationMs.push_back(times.simulation);
        publishMs.push_back(times.publish);
        drawMs.push_back(times.draw);
      }
      writePending(slots[index]);
    }

    const double sim = median(simulationMs), publish = median(publishMs), draw = median(drawMs);
    std::printf("GPU time per frame, median of %zu frames (timestamps):\n", simulationMs.size());
    std::printf("  simulation %8.3f ms  (%.2f steps per frame, %u x %u cells)\n", sim, double(steps) / frames, grid, grid);
    std::printf("  publish    %8.3f ms\n", publish);
    std::printf("  draw       %8.3f ms  (caustics + sky, terrain, boat, water at %u x %u)\n", draw, width, height);
    std::printf("  total      %8.3f ms  (simulation + publish = %.1f%% of the frame)\n", sim + publish + draw,
                100.0 * (sim + publish) / std::max(sim + publish + draw, 1e-9));
    std::printf("non-finite cells reset: %u\n", simulation.sim().nonFiniteCellsWhenIdle());
    for (const std::string& path : written) std::printf("wrote %s\n", path.c_str());

    for (Slot& slot : slots) {
      pond::destroy(vkDevice, slot);
      objects.destroy(slot.pixels);
    }
    objects.destroy(color);
    if (validation && gpu.validationMessageCount() != 0) {
      std::fprintf(stderr, "glint-water: %u validation message(s)\n", gpu.validationMessageCount());
      return 1;
    }
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "glint-water: %s\n", error.what());
    return 1;
  }
}
