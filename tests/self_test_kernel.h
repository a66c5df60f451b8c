// A compute pipeline built from the embedded self_test shader, with the R32F image it writes: the
// smallest proof that embedded SPIR-V, pipelines, descriptors and dispatch all work on a device.
#pragma once

#include <glint/context.h>
#include <glint/headless.h>

#include <vector>

#include "pipelines.h"
#include "resources.h"

namespace glint::test {

class SelfTestKernel {
 public:
  static constexpr uint32_t kWidth = 37;  // not a multiple of the workgroup size on purpose
  static constexpr uint32_t kHeight = 21;
  static constexpr float kScale = 0.5f;
  static constexpr float kOffset = 3.0f;

  static Result<SelfTestKernel> create(const detail::ContextState& context);
  SelfTestKernel(SelfTestKernel&& other) noexcept;
  ~SelfTestKernel();

  // Records the dispatch and leaves the image ready for a copy (kTransferSource).
  void record(VkCommandBuffer cmd) const;
  const detail::GpuImage& image() const { return image_; }
  // The image as a HeadlessDevice transfer region (R32F, kWidth x kHeight) in `state`: kTransferSource
  // after record(), nothing before anything has written it.
  ImageRegion region(const ImageState& state = {}) const {
    ImageRegion region;
    region.image = image_.image;
    region.format = VK_FORMAT_R32_SFLOAT;
    region.width = kWidth;
    region.height = kHeight;
    region.state = state;
    return region;
  }
  // Compares texels read back from the image with the expected pattern; returns the mismatches.
  static uint32_t countMismatches(const std::vector<float>& texels);

 private:
  SelfTestKernel() = default;
  const detail::ContextState* context_ = nullptr;
  detail::ComputePipeline pipeline_;
  detail::GpuImage image_;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace glint::test
