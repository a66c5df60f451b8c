// Links glint::glint and uses it: creates the headless device and its context (with the validation
// layer and synchronization validation), and checks that the device is usable. Exits 0 on success, and
// only if the layer reported nothing.
#include <glint/context.h>
#include <glint/headless.h>
#include <glint/reference.h>
#include <glint/wave_sim.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  glint::HeadlessDesc desc;
  desc.validation = true;
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(desc);
  if (!device) {
    std::fprintf(stderr, "consumer: %s\n", device.message().c_str());
    return 1;
  }
  const glint::DeviceRequirements requirements = glint::deviceRequirements();
  std::printf("consumer: glint context on %s (needs Vulkan %u.%u)\n", device->deviceName().c_str(),
              VK_API_VERSION_MAJOR(requirements.apiVersion), VK_API_VERSION_MINOR(requirements.apiVersion));
  // The water, as an engine would use it: created, recorded, and its CPU reference stepped.
  glint::WaveSimDesc waveDesc;
  waveDesc.width = 16;
  waveDesc.height = 16;
  glint::Result<glint::WaveSim> sim = glint::WaveSim::create(device->context(), waveDesc);
  if (!sim) {
    std::fprintf(stderr, "consumer: %s\n", sim.message().c_str());
    return 1;
  }
  uint32_t steps = 0;
  if (!sim->addDrop({8.0f, 8.0f, 3.0f, 0.1f}) ||
      !device->submit([&](VkCommandBuffer cmd) { steps = sim->record(cmd, 1.0 / 60.0); }) || steps != 1) {
    std::fprintf(stderr, "consumer: recording one step of the water failed (%u steps)\n", steps);
    return 1;
  }
  // The GPU's heights against the CPU reference after the same drop and step.
  glint::reference::WaveReference reference({16, 16, sim->courantSquared(), sim->dampingPerStep()});
  reference.addDrop({8.0f, 8.0f, 3.0f, 0.1f});
  reference.applyDisturbances();
  reference.step();
  const glint::WaveStateImages state = sim->stateImages();
  glint::ImageRegion region;
  region.image = state.current;
  region.format = state.format;
  region.width = state.width;
  region.height = state.height;
  region.state = state.state;
  glint::Result<std::vector<float>> heights = device->readImageFloats(region);
  if (!heights || heights->size() != reference.heights().size()) {
    std::fprintf(stderr, "consumer: reading the heights back failed: %s\n", heights ? "wrong size" : heights.message().c_str());
    return 1;
  }
  float largest = 0.0f, difference = 0.0f;
  for (size_t i = 0; i < heights->size(); ++i) {
    largest = std::max(largest, std::fabs(reference.heights()[i]));
    difference = std::max(difference, std::fabs((*heights)[i] - reference.heights()[i]));
  }
  if (!(largest > 0.05f) || !(difference <= 1e-6f)) {
    std::fprintf(stderr, "consumer: the GPU heights differ from the reference by %g (largest height %g)\n",
                 double(difference), double(largest));
    return 1;
  }
  if (const uint32_t messages = device->validationMessageCount(); messages > 0) {
    std::fprintf(stderr, "consumer: %u validation message(s), the last: %s\n", messages,
                 device->lastValidationMessage().c_str());
    return 1;
  }
  std::printf("consumer: one WaveSim step matches the CPU reference (largest difference %g)\n", double(difference));
  return 0;
}
