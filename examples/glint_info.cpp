// glint-info: which device glint picks here, and what glint needs of a device.
#include <glint/context.h>
#include <glint/headless.h>

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{"Shows the device glint's headless tools use and what glint needs of a device."};
  std::string device;
  bool validation = false;
  app.add_option("--device", device, "device index or part of its name (default: GLINT_DEVICE, else lavapipe)");
  app.add_flag("--validate", validation, "enable the Khronos validation layer");
  CLI11_PARSE(app, argc, argv);

  glint::HeadlessDesc desc;
  desc.device = device;
  desc.validation = validation;
  glint::Result<glint::HeadlessDevice> created = glint::HeadlessDevice::create(desc);
  if (!created) {
    std::fprintf(stderr, "glint-info: %s\n", created.message().c_str());
    return 1;
  }
  const glint::DeviceRequirements requirements = glint::deviceRequirements();
  std::printf("device: %s\n", created->driverInfo().c_str());
  std::printf("glint needs: Vulkan %u.%u, synchronization2, shaderStorageImageExtendedFormats\n",
              VK_API_VERSION_MAJOR(requirements.apiVersion), VK_API_VERSION_MINOR(requirements.apiVersion));
  std::printf("max 2D image size: %u\n", created->context().limits().maxImageDimension2D);
  return 0;
}
