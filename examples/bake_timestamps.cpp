#include "bake_timestamps.h"

namespace glint::bake {

Timestamps::Timestamps(HeadlessDevice& device, uint32_t count)
    : device_(device.device()), count_(count), periodNs_(device.timestampPeriodNs()) {
  if (periodNs_ <= 0) {
    why_ = "the device's queue has no timestamps";
    return;
  }
  const PFN_vkGetDeviceProcAddr get = device.getDeviceProcAddr();
  auto load = [&](const char* name) {
    PFN_vkVoidFunction function = get(device_, name);
    if (function == nullptr && why_.empty()) why_ = std::string("the device has no ") + name;
    return function;
  };
  const auto create = reinterpret_cast<PFN_vkCreateQueryPool>(load("vkCreateQueryPool"));
  destroy_ = reinterpret_cast<PFN_vkDestroyQueryPool>(load("vkDestroyQueryPool"));
  reset_ = reinterpret_cast<PFN_vkCmdResetQueryPool>(load("vkCmdResetQueryPool"));
  write_ = reinterpret_cast<PFN_vkCmdWriteTimestamp2>(load("vkCmdWriteTimestamp2"));
  results_ = reinterpret_cast<PFN_vkGetQueryPoolResults>(load("vkGetQueryPoolResults"));
  if (!why_.empty()) return;
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  if (const VkResult result = create(device_, &info, nullptr, &pool_); result != VK_SUCCESS) {
    pool_ = VK_NULL_HANDLE;
    why_ = "vkCreateQueryPool failed (VkResult " + std::to_string(int(result)) + ")";
  }
}

Timestamps::~Timestamps() {
  if (pool_ != VK_NULL_HANDLE) destroy_(device_, pool_, nullptr);
}

void Timestamps::reset(VkCommandBuffer cmd) const {
  if (pool_ != VK_NULL_HANDLE) reset_(cmd, pool_, 0, count_);
}

void Timestamps::mark(VkCommandBuffer cmd, uint32_t query) const {
  if (pool_ != VK_NULL_HANDLE) write_(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, pool_, query);
}

double Timestamps::milliseconds(uint32_t from) const {
  if (pool_ == VK_NULL_HANDLE || from + 1 >= count_) return -1;
  uint64_t ticks[2] = {};
  if (results_(device_, pool_, from, 2, sizeof ticks, ticks, sizeof(uint64_t),
               VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT) != VK_SUCCESS)
    return -1;
  return double(ticks[1] - ticks[0]) * periodNs_ * 1e-6;
}

}  // namespace glint::bake
