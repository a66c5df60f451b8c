// Links glint::glint and uses it: creates the headless device and its context, and checks that the
// device is usable. Exits 0 on success.
#include <glint/context.h>
#include <glint/headless.h>

#include <cstdio>

int main() {
  glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create();
  if (!device) {
    std::fprintf(stderr, "consumer: %s\n", device.message().c_str());
    return 1;
  }
  const glint::DeviceRequirements requirements = glint::deviceRequirements();
  std::printf("consumer: glint context on %s (needs Vulkan %u.%u)\n", device->deviceName().c_str(),
              VK_API_VERSION_MAJOR(requirements.apiVersion), VK_API_VERSION_MINOR(requirements.apiVersion));
  return device->context().device() == device->device() ? 0 : 1;
}
