// GPU timestamps for glint-bake's subcommands, through the device's own functions (the tools never link
// the Vulkan loader). One pool of queries, destroyed with the object, so no exit path leaves it behind.
#pragma once

#include <glint/headless.h>

#include <cstdint>
#include <string>

namespace glint::bake {

class Timestamps {
 public:
  // A pool of `count` timestamp queries on `device`, or, when the queue has no timestamps or the device
  // lacks a function, none: then whyUnavailable() says which, and reset, mark and milliseconds do nothing.
  Timestamps(HeadlessDevice& device, uint32_t count);
  ~Timestamps();
  Timestamps(const Timestamps&) = delete;
  Timestamps& operator=(const Timestamps&) = delete;

  bool available() const { return pool_ != VK_NULL_HANDLE; }
  const std::string& whyUnavailable() const { return why_; }

  void reset(VkCommandBuffer cmd) const;                  // every query of the pool
  void mark(VkCommandBuffer cmd, uint32_t query) const;   // after all commands before it
  // Milliseconds from query `from` to query `from + 1` of a finished submission; negative without
  // timestamps or when the results cannot be read.
  double milliseconds(uint32_t from) const;

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  uint32_t count_ = 0;
  double periodNs_ = 0;
  PFN_vkDestroyQueryPool destroy_ = nullptr;
  PFN_vkCmdResetQueryPool reset_ = nullptr;
  PFN_vkCmdWriteTimestamp2 write_ = nullptr;
  PFN_vkGetQueryPoolResults results_ = nullptr;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  std::string why_;
};

}  // namespace glint::bake
