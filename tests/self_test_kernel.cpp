#include "self_test_kernel.h"

#include <glint_shaders/self_test_comp.spv.h>

#include <utility>

#include "shader_interface.h"
#include "sync.h"

namespace glint::test {

Result<SelfTestKernel> SelfTestKernel::create(const detail::ContextState& context) {
  SelfTestKernel kernel;
  kernel.context_ = &context;
  const VkDescriptorSetLayoutBinding bindings[] = {detail::computeBinding(0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE)};
  detail::ComputePipelineDesc desc;
  desc.name = "self test";
  desc.spirv = spirv::self_test_comp;
  desc.bindings = bindings;
  desc.pushConstantSize = sizeof(gpu::SelfTestConstants);
  Result<detail::ComputePipeline> pipeline = detail::createComputePipeline(context, desc);
  if (!pipeline) return pipeline.status();
  kernel.pipeline_ = pipeline.value();

  detail::ImageDesc imageDesc;
  imageDesc.format = VK_FORMAT_R32_SFLOAT;
  imageDesc.width = kWidth;
  imageDesc.height = kHeight;
  imageDesc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  imageDesc.name = "self test image";
  Result<detail::GpuImage> image = detail::createImage(context, imageDesc);
  if (!image) return image.status();
  kernel.image_ = image.value();

  Result<VkDescriptorPool> pool = detail::createDescriptorPool(context, bindings, 1, "self test");
  if (!pool) return pool.status();
  kernel.pool_ = pool.value();
  Result<VkDescriptorSet> set = detail::allocateDescriptorSet(context, kernel.pool_, kernel.pipeline_.setLayout, "self test");
  if (!set) return set.status();
  kernel.set_ = set.value();
  detail::DescriptorWriter(kernel.set_).storageImage(0, kernel.image_.view).update(context);
  return kernel;
}

SelfTestKernel::SelfTestKernel(SelfTestKernel&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)),
      pipeline_(std::exchange(other.pipeline_, {})),
      image_(std::exchange(other.image_, {})),
      pool_(std::exchange(other.pool_, VK_NULL_HANDLE)),
      set_(std::exchange(other.set_, VK_NULL_HANDLE)) {}

SelfTestKernel::~SelfTestKernel() {
  if (context_ == nullptr) return;
  if (pool_ != VK_NULL_HANDLE) context_->vk.vkDestroyDescriptorPool(context_->device, pool_, context_->allocator);
  detail::destroy(*context_, image_);
  detail::destroy(*context_, pipeline_);
}

void SelfTestKernel::record(VkCommandBuffer cmd) const {
  const detail::VulkanFunctions& vk = context_->vk;
  const ImageState storageWrite{VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT};
  detail::pipelineBarrier(vk, cmd, {detail::imageBarrier(image_.image, ImageState{}, storageWrite)});
  detail::bindCompute(*context_, cmd, pipeline_, set_);
  const gpu::SelfTestConstants constants{kWidth, kHeight, kScale, kOffset};
  detail::pushConstants(*context_, cmd, pipeline_, constants);
  vk.vkCmdDispatch(cmd, detail::divideRoundingUp(kWidth, gpu::kSelfTestGroupSize),
                   detail::divideRoundingUp(kHeight, gpu::kSelfTestGroupSize), 1);
  detail::pipelineBarrier(vk, cmd, {detail::imageBarrier(image_.image, storageWrite, kTransferSource)});
}

uint32_t SelfTestKernel::countMismatches(const std::vector<float>& texels) {
  uint32_t mismatches = 0;
  if (texels.size() != size_t(kWidth) * kHeight) return kWidth * kHeight;
  for (uint32_t y = 0; y < kHeight; ++y)
    for (uint32_t x = 0; x < kWidth; ++x)
      if (texels[y * kWidth + x] != kScale * float(x + 1000 * y) + kOffset) ++mismatches;
  return mismatches;
}

}  // namespace glint::test
