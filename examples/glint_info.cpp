// glint-info: which device glint picks here, and what glint needs of a device.
#include <glint/context.h>
#include <glint/headless.h>

#include <cstdio>
#include <iostream>

#include "glint_info_options.h"

int main(int argc, char** argv) {
  glint::tools::InfoOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseInfoArguments({argv + 1, argv + argc}, options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;

  glint::HeadlessDesc desc;
  desc.device = options.device;
  desc.validation = options.validation;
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
