#include "pond_frame.h"

namespace pond {

void waitForSlot(VkDevice device, const FrameSlot& slot) {
  check(vkWaitForFences(device, 1, &slot.fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

void beginFrame(VkDevice device, const FrameSlot& slot) {
  check(vkResetFences(device, 1, &slot.fence), "vkResetFences");
  check(vkResetCommandPool(device, slot.pool, 0), "vkResetCommandPool");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vkBeginCommandBuffer(slot.cmd, &begin), "vkBeginCommandBuffer");
}

uint32_t recordFrame(VkCommandBuffer cmd, uint32_t slotIndex, PondSimulation& simulation, PondRenderer& renderer,
                     FrameTimer& timer, float frameSeconds, float seconds, PondFrame view, const FrameTarget& target) {
  const glint::WaveTimestamps stamps = timer.waveTimestamps(cmd, slotIndex);
  const uint32_t steps = simulation.record(cmd, frameSeconds, seconds, &stamps);
  // The target's old contents are not needed: the sky covers every pixel.
  imageBarrier(cmd, target.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
               VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, target.lastStages, target.lastAccess,
               VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
  view.seconds = seconds;
  view.boat = simulation.boatPose();
  view.showBoat = simulation.boat();
  renderer.record(cmd, slotIndex, view, target.view);
  timer.mark(cmd, slotIndex, Stage::draw);
  return steps;
}

void submitFrame(VkQueue queue, const FrameSlot& slot) {
  check(vkEndCommandBuffer(slot.cmd), "vkEndCommandBuffer");
  VkCommandBufferSubmitInfo commandInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  commandInfo.commandBuffer = slot.cmd;
  VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &commandInfo;
  check(vkQueueSubmit2(queue, 1, &submit, slot.fence), "vkQueueSubmit2");
}

}  // namespace pond
