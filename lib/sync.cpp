#include "sync.h"

#include <cstdio>

#include "context_state.h"

namespace glint::detail {

std::string queueStagesProblem(const ContextState& context, VkPipelineStageFlags2 stages, std::string_view field) {
  const VkPipelineStageFlags2 graphics = stages & kGraphicsOnlyStages;
  if (graphics == 0 || (context.queueFlags & VK_QUEUE_GRAPHICS_BIT) != 0) return {};
  char hex[2][24];
  std::snprintf(hex[0], sizeof hex[0], "0x%llx", static_cast<unsigned long long>(stages));
  std::snprintf(hex[1], sizeof hex[1], "0x%llx", static_cast<unsigned long long>(graphics));
  return std::string(field) + ".stages = " + hex[0] + ": names graphics stages (" + hex[1] + "), and queue family " +
         std::to_string(context.queueFamilyIndex) +
         ", glint's (ContextDesc.queueFamilyIndex), has no graphics; a compute queue's barriers may name compute, "
         "transfer and host stages (e.g. glint::kSampledByCompute)";
}

std::string readerStateProblem(const ContextState& context, const ImageState& state, std::string_view field,
                               std::string_view image, bool transferSource) {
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
  if (std::string problem = queueStagesProblem(context, state.stages, field); !problem.empty()) return problem;
  if (state.access == VK_ACCESS_2_NONE)
    return name + ".access = 0: name the accesses that read " + std::string(image) +
           " (glint's writes are made visible to those, and to nothing else)";
  return {};
}

std::string handBackProblem(const ContextState& context, const ImageState& after, VkImageLayout heldLayout,
                            std::string_view field, std::string_view image) {
  const std::string name(field);
  if (!keepsContents(after.layout))
    return name + ".layout = " + std::to_string(int(after.layout)) +
           ": it holds no contents in that layout (give the one it is in and is used in next)";
  // A barrier to no stage would order the hand-back before nothing the engine does next.
  if (after.stages == VK_PIPELINE_STAGE_2_NONE)
    return name + ".stages = 0: name the stages that use " + std::string(image) + " next";
  if (std::string problem = queueStagesProblem(context, after.stages, field); !problem.empty()) return problem;
  if (after.access == VK_ACCESS_2_NONE && after.layout != heldLayout)
    return name + ".access = 0: glint moves " + std::string(image) + " from layout " + std::to_string(int(heldLayout)) +
           " to " + std::to_string(int(after.layout)) +
           ", a write that only the accesses named here see: name those that use it next";
  return {};
}

}  // namespace glint::detail
