#include "sync.h"

namespace glint::detail {

std::string readerStateProblem(const ImageState& state, std::string_view field, std::string_view image,
                               bool transferSource) {
  const VkImageLayout layout = state.layout;
  const bool readable = layout == VK_IMAGE_LAYOUT_GENERAL || layout == VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL ||
                        layout == VK_IMAGE_LAYOUT_READ_ONLY_OPTIMAL ||
                        (transferSource && layout == VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  const std::string name(field);
  if (!readable)
    return name + ".layout = " + std::to_string(int(layout)) +
           (transferSource ? ": must be GENERAL, SHADER_READ_ONLY_OPTIMAL, READ_ONLY_OPTIMAL or TRANSFER_SRC_OPTIMAL"
                           : ": must be GENERAL, SHADER_READ_ONLY_OPTIMAL or READ_ONLY_OPTIMAL");
  if (state.stages == VK_PIPELINE_STAGE_2_NONE)
    return name + ".stages = 0: name the stages that read " + std::string(image);
  if (state.access == VK_ACCESS_2_NONE)
    return name + ".access = 0: name the accesses that read " + std::string(image) +
           " (glint's writes are made visible to those, and to nothing else)";
  return {};
}

}  // namespace glint::detail
