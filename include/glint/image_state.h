// glint/image_state.h: the synchronization2 state of an image at a hand-over point.
//
// Every image that crosses glint's API (handed in by the engine or handed out by glint) travels with
// an ImageState: the layout it is in, and the stages and accesses of the work that last touched it
// (when handed in) or that will next touch it (when handed out). glint records the barriers between
// those and its own work; the engine needs no barrier of its own around a glint call. The stages must
// be ones the queue family of glint's Context can name (no graphics stages on a compute-only family).
// When glint hands an engine image back in a layout other than the one it held the image in, the
// accesses must be named too: the layout transition is a write, and only those accesses see it.
#pragma once

#include <vulkan/vulkan_core.h>

namespace glint {

struct ImageState {
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 access = VK_ACCESS_2_NONE;
};

// Read as a sampled texture by the vertex and fragment stages: the default hand-out state.
inline constexpr ImageState kSampledByVertexAndFragment{
    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
    VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};

// Read as a sampled texture by compute shaders.
inline constexpr ImageState kSampledByCompute{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                              VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                              VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};

// Read by a transfer (a copy to a buffer, for instance).
inline constexpr ImageState kTransferSource{VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                            VK_PIPELINE_STAGE_2_COPY_BIT,
                                            VK_ACCESS_2_TRANSFER_READ_BIT};

}  // namespace glint
