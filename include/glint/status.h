// glint/status.h: how every glint function reports failure.
//
// No exception crosses glint's API (the core library is built with -fno-exceptions -fno-rtti).
// A function that can fail returns a Status, or a Result<T> that holds either a T or a Status.
// A failed Status carries a code, the VkResult when a Vulkan call failed, and a message that names
// the bad field and its value, e.g. "WaveSimDesc.stepRate = 0: must be a positive number of steps per
// second".
#pragma once

#include <vulkan/vulkan_core.h>

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace glint {

enum class ErrorCode {
  ok = 0,
  invalidArgument,    // a description field or argument is out of range; nothing was created
  missingFeature,     // the device lacks (or the engine did not enable) a version, feature or extension
  unsupportedFormat,  // a format lacks the usage glint needs on this device
  vulkanError,        // a Vulkan call failed; Status::vkResult says how
  outOfMemory,        // host or device memory ran out (vkResult tells which when Vulkan reported it)
  ioError,            // a file could not be read or written (glint::io)
  invalidFile,        // a file was read but its content is unusable (glint::io)
};

const char* toString(ErrorCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;  // success

  static Status error(ErrorCode code, std::string message) {
    return Status(code, VK_SUCCESS, std::move(message));
  }
  // A failed Vulkan call: `what` names the call and its purpose.
  static Status vulkan(VkResult result, std::string what);

  bool ok() const { return code_ == ErrorCode::ok; }
  explicit operator bool() const { return ok(); }
  ErrorCode code() const { return code_; }
  VkResult vkResult() const { return vkResult_; }
  const std::string& message() const { return message_; }

 private:
  Status(ErrorCode code, VkResult result, std::string message)
      : code_(code), vkResult_(result), message_(std::move(message)) {}

  ErrorCode code_ = ErrorCode::ok;
  VkResult vkResult_ = VK_SUCCESS;
  std::string message_;
};

// Either a value or a failed Status. Check ok() before value().
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T&& value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {
    if (status_.ok()) status_ = Status::error(ErrorCode::invalidArgument, "Result built from a success Status without a value");
  }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  // The value of a failed Result does not exist: asserted in builds without NDEBUG.
  T& value() & { return (assert(ok()), *value_); }
  const T& value() const& { return (assert(ok()), *value_); }
  T&& value() && { return (assert(ok()), std::move(*value_)); }
  T* operator->() { return (assert(ok()), &*value_); }
  const T* operator->() const { return (assert(ok()), &*value_); }
  T& operator*() & { return (assert(ok()), *value_); }

  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace glint
