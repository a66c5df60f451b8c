// GPU timestamps around the stages of a frame, ringed over frames in flight: a slot's results are read
// when the slot comes round again (its fence has been waited on), so reading them never stalls.
#pragma once

#include <glint/headless.h>
#include <glint/wave_sim.h>

#include <vulkan/vulkan.h>

#include <cstdint>

namespace pond {

enum class Stage : uint32_t { simulation = 0, publish = 1, draw = 2 };
inline constexpr uint32_t kStageCount = 3;

struct StageTimes {
  double simulation = 0, publish = 0, draw = 0;  // milliseconds; 0 until measured
  bool valid = false;
  double total() const { return simulation + publish + draw; }
};

class FrameTimer {
 public:
  FrameTimer(glint::HeadlessDevice& device, uint32_t slots);
  ~FrameTimer();
  FrameTimer(const FrameTimer&) = delete;
  FrameTimer& operator=(const FrameTimer&) = delete;

  // Resets the slot's queries and hands WaveSim the first three: WaveSim::record stamps the start, the
  // end of the steps (simulation) and the end of the publish.
  glint::WaveTimestamps waveTimestamps(VkCommandBuffer cmd, uint32_t slot);
  void mark(VkCommandBuffer cmd, uint32_t slot, Stage ended);  // stamps the end of a later stage (draw)
  // The slot's last recorded frame, if its GPU work has finished and it was timed.
  StageTimes collect(uint32_t slot);

 private:
  VkDevice device_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  double periodMs_;
  std::vector<bool> recorded_;
};

}  // namespace pond
