// Links glint::glint and uses it: creates the headless device and its context (with the validation
// layer and synchronization validation), and checks that the device is usable. Exits 0 on success, and
// only if the layer reported nothing.
#include <glint/context.h>
#include <glint/headless.h>
#include <glint/reference.h>
#include <glint/wave_sim.h>

#include <cstdio>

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
  if (!sim->addDrop({8.0f, 8.0f, 3.0f, 0.1f}) ||
      !device->submit([&](VkCommandBuffer cmd) { sim->record(cmd, 1.0 / 60.0); })) {
    std::fprintf(stderr, "consumer: recording the water failed\n");
    return 1;
  }
  glint::reference::WaveReference reference({16, 16, sim->courantSquared()});
  reference.addDrop({8.0f, 8.0f, 3.0f, 0.1f});
  reference.applyDisturbances();
  reference.step();
  if (const uint32_t messages = device->validationMessageCount(); messages > 0) {
    std::fprintf(stderr, "consumer: %u validation message(s), the last: %s\n", messages,
                 device->lastValidationMessage().c_str());
    return 1;
  }
  return device->context().device() == device->device() && reference.heightAt(8, 8) > 0.0f ? 0 : 1;
}
