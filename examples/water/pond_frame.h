// One frame of the pond as every program that shows it records it (glint-water, the viewer and
// glint-bench): the simulation's steps and publish, then the draw into a colour target, each stage
// timed. Only what differs between them (where the target comes from and goes) stays with them.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

#include "frame_timer.h"
#include "gpu_objects.h"
#include "pond_renderer.h"
#include "pond_simulation.h"

namespace pond {

// The colour target of a frame, and what last touched it (in the previous frame, or the swapchain's
// acquire): the barrier into colour-attachment use waits on those stages and accesses.
struct FrameTarget {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkPipelineStageFlags2 lastStages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkAccessFlags2 lastAccess = VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
};

// Waits for the device to go idle when it goes out of scope. Declared after the objects a frame loop
// uses, it runs before their destructors, also when an exception leaves the loop with frames in flight
// (a failed PNG write, say), so nothing is destroyed while the GPU may still use it.
class IdleOnExit {
 public:
  explicit IdleOnExit(VkDevice device) : device_(device) {}
  IdleOnExit(const IdleOnExit&) = delete;
  IdleOnExit& operator=(const IdleOnExit&) = delete;
  ~IdleOnExit() { vkDeviceWaitIdle(device_); }

 private:
  VkDevice device_;
};

// Waits until the slot's previous frame has finished on the GPU.
void waitForSlot(VkDevice device, const FrameSlot& slot);
// Resets the slot's fence and command pool and begins its command buffer (one-time submit).
void beginFrame(VkDevice device, const FrameSlot& slot);

// Records the simulation for `frameSeconds` ending at `seconds`, then the pond drawn into `target`,
// left in COLOR_ATTACHMENT_OPTIMAL. `view` gives the camera; its time and boat come from the
// simulation. `slotIndex` picks the renderer's and the timer's per-frame resources. Returns the
// simulation steps recorded.
uint32_t recordFrame(VkCommandBuffer cmd, uint32_t slotIndex, PondSimulation& simulation, PondRenderer& renderer,
                     FrameTimer& timer, float frameSeconds, float seconds, PondFrame view, const FrameTarget& target);

// Ends the slot's command buffer and submits it alone, signalling the slot's fence.
void submitFrame(VkQueue queue, const FrameSlot& slot);

}  // namespace pond
