#include "frame_timer.h"

#include "gpu_objects.h"

namespace pond {

namespace {
constexpr uint32_t kQueriesPerSlot = kStageCount + 1;
}

FrameTimer::FrameTimer(glint::HeadlessDevice& device, uint32_t slots)
    : device_(device.device()), periodMs_(device.timestampPeriodNs() * 1e-6), recorded_(slots, false) {
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = kQueriesPerSlot * slots;
  check(vkCreateQueryPool(device_, &info, nullptr, &pool_), "vkCreateQueryPool");
}

FrameTimer::~FrameTimer() { vkDestroyQueryPool(device_, pool_, nullptr); }

glint::WaveTimestamps FrameTimer::waveTimestamps(VkCommandBuffer cmd, uint32_t slot) {
  vkCmdResetQueryPool(cmd, pool_, slot * kQueriesPerSlot, kQueriesPerSlot);
  recorded_[slot] = true;
  return {pool_, slot * kQueriesPerSlot};
}

void FrameTimer::mark(VkCommandBuffer cmd, uint32_t slot, Stage ended) {
  vkCmdWriteTimestamp2(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, slot * kQueriesPerSlot + uint32_t(ended) + 1);
}

StageTimes FrameTimer::collect(uint32_t slot) {
  StageTimes times;
  if (!recorded_[slot] || periodMs_ <= 0) return times;
  uint64_t stamps[kQueriesPerSlot];
  const VkResult result = vkGetQueryPoolResults(device_, pool_, slot * kQueriesPerSlot, kQueriesPerSlot, sizeof(stamps),
                                                stamps, sizeof(uint64_t), VK_QUERY_RESULT_64_BIT);
  if (result != VK_SUCCESS) return times;  // VK_NOT_READY: not finished yet, nothing to report
  times.simulation = double(stamps[1] - stamps[0]) * periodMs_;
  times.publish = double(stamps[2] - stamps[1]) * periodMs_;
  times.draw = double(stamps[3] - stamps[2]) * periodMs_;
  times.valid = true;
  return times;
}

}  // namespace pond
