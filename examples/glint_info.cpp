// glint-info: which device glint picks here, and what glint needs of a device.
#include <glint/context.h>
#include <glint/headless.h>

#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>

#include "glint_info_options.h"

namespace {

// Every VkBool32 member of the two feature structs DeviceRequirements holds, so that the list printed is
// whatever deviceRequirements() asks for; the static_asserts below fail if a struct gains a member.
#define GLINT_FEATURES_1_0(X)                                                                                      \
  X(robustBufferAccess) X(fullDrawIndexUint32) X(imageCubeArray) X(independentBlend) X(geometryShader)            \
  X(tessellationShader) X(sampleRateShading) X(dualSrcBlend) X(logicOp) X(multiDrawIndirect)                      \
  X(drawIndirectFirstInstance) X(depthClamp) X(depthBiasClamp) X(fillModeNonSolid) X(depthBounds) X(wideLines)    \
  X(largePoints) X(alphaToOne) X(multiViewport) X(samplerAnisotropy) X(textureCompressionETC2)                    \
  X(textureCompressionASTC_LDR) X(textureCompressionBC) X(occlusionQueryPrecise) X(pipelineStatisticsQuery)       \
  X(vertexPipelineStoresAndAtomics) X(fragmentStoresAndAtomics) X(shaderTessellationAndGeometryPointSize)         \
  X(shaderImageGatherExtended) X(shaderStorageImageExtendedFormats) X(shaderStorageImageMultisample)              \
  X(shaderStorageImageReadWithoutFormat) X(shaderStorageImageWriteWithoutFormat)                                  \
  X(shaderUniformBufferArrayDynamicIndexing) X(shaderSampledImageArrayDynamicIndexing)                            \
  X(shaderStorageBufferArrayDynamicIndexing) X(shaderStorageImageArrayDynamicIndexing) X(shaderClipDistance)      \
  X(shaderCullDistance) X(shaderFloat64) X(shaderInt64) X(shaderInt16) X(shaderResourceResidency)                 \
  X(shaderResourceMinLod) X(sparseBinding) X(sparseResidencyBuffer) X(sparseResidencyImage2D)                     \
  X(sparseResidencyImage3D) X(sparseResidency2Samples) X(sparseResidency4Samples) X(sparseResidency8Samples)      \
  X(sparseResidency16Samples) X(sparseResidencyAliased) X(variableMultisampleRate) X(inheritedQueries)
#define GLINT_FEATURES_1_3(X)                                                                                      \
  X(robustImageAccess) X(inlineUniformBlock) X(descriptorBindingInlineUniformBlockUpdateAfterBind)                \
  X(pipelineCreationCacheControl) X(privateData) X(shaderDemoteToHelperInvocation) X(shaderTerminateInvocation)   \
  X(subgroupSizeControl) X(computeFullSubgroups) X(synchronization2) X(textureCompressionASTC_HDR)                \
  X(shaderZeroInitializeWorkgroupMemory) X(dynamicRendering) X(shaderIntegerDotProduct) X(maintenance4)

#define GLINT_COUNT(name) +1
static_assert(sizeof(VkPhysicalDeviceFeatures) == (0 GLINT_FEATURES_1_0(GLINT_COUNT)) * sizeof(VkBool32));
static_assert(offsetof(VkPhysicalDeviceVulkan13Features, maintenance4) + sizeof(VkBool32) -
                  offsetof(VkPhysicalDeviceVulkan13Features, robustImageAccess) ==
              (0 GLINT_FEATURES_1_3(GLINT_COUNT)) * sizeof(VkBool32));
#undef GLINT_COUNT

// "Vulkan 1.3, <each feature asked for>, <the workgroup limit>, <each extension>".
std::string describe(const glint::DeviceRequirements& requirements) {
  std::string text = "Vulkan " + std::to_string(VK_API_VERSION_MAJOR(requirements.apiVersion)) + "." +
                     std::to_string(VK_API_VERSION_MINOR(requirements.apiVersion));
#define GLINT_1_0(name) if (requirements.features.name) text += ", " #name;
#define GLINT_1_3(name) if (requirements.features13.name) text += ", " #name;
  GLINT_FEATURES_1_0(GLINT_1_0)
  GLINT_FEATURES_1_3(GLINT_1_3)
#undef GLINT_1_3
#undef GLINT_1_0
  text += ", maxComputeWorkGroupInvocations >= " + std::to_string(requirements.minComputeWorkGroupInvocations);
  for (uint32_t i = 0; i < requirements.extensionCount; ++i) text += std::string(", ") + requirements.extensions[i];
  return text;
}

}  // namespace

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
  std::printf("device: %s\n", created->driverInfo().c_str());
  std::printf("glint needs: %s\n", describe(glint::deviceRequirements()).c_str());
  std::printf("max 2D image size: %u\n", created->context().limits().maxImageDimension2D);
  return 0;
}
