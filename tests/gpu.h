// The device every GPU test uses: lavapipe (unless GLINT_DEVICE says otherwise), created on first use,
// once per test process, with the validation layer and synchronization validation on.
//
// Every test that touches the GPU declares a GpuTest at its top: when the test ends it fails the test
// if any validation warning or error was reported during it, or if the test left a glint object, device
// memory or host memory allocated through the test device's Context (see resource_ledger.h). The test main also fails the whole run
// if a message arrived outside such a scope.
#pragma once

#include <glint/headless.h>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "resource_ledger.h"

namespace glint::test {

HeadlessDevice& device();
Context& context();

// Total validation messages seen by this process, including before the last reset.
uint32_t totalValidationMessages();

class GpuTest {
 public:
  GpuTest();
  ~GpuTest();
  GpuTest(const GpuTest&) = delete;
  GpuTest& operator=(const GpuTest&) = delete;

 private:
  uint32_t messagesAtStart_ = 0;
  LedgerSnapshot ledgerAtStart_;
};

// While one lives, a message that is exactly one of `messages` is not counted as a failure: for tests
// that inject a failure on purpose. Mesa's drivers report each VkResult error they return to the debug
// messenger, with the bare result name as the message ("VK_ERROR_OUT_OF_HOST_MEMORY"). One at a time.
class ToleratedMessages {
 public:
  explicit ToleratedMessages(std::vector<std::string> messages);
  ~ToleratedMessages();
  ToleratedMessages(const ToleratedMessages&) = delete;
  ToleratedMessages& operator=(const ToleratedMessages&) = delete;
  uint32_t seen() const;
};

// While one lives, context() takes its queue family for a compute-only one (VK_QUEUE_COMPUTE_BIT and
// VK_QUEUE_TRANSFER_BIT, what a GPU's async compute family has): lavapipe has a single family, with
// graphics, and glint consults the flags only to refuse what such a family's barriers cannot name. For
// tests of those refusals only; nothing may be recorded while one lives.
class ComputeOnlyQueue {
 public:
  ComputeOnlyQueue();
  ~ComputeOnlyQueue();
  ComputeOnlyQueue(const ComputeOnlyQueue&) = delete;
  ComputeOnlyQueue& operator=(const ComputeOnlyQueue&) = delete;

 private:
  uint32_t realFlags_ = 0;
};

}  // namespace glint::test

// Asserts that a Status or Result succeeded, printing its message when it did not.
#define GLINT_REQUIRE_OK(expr)                      \
  do {                                              \
    const auto& glint_status_ = (expr);             \
    INFO(glint_status_message(glint_status_));      \
    REQUIRE(glint_status_.ok());                    \
  } while (0)

inline const std::string& glint_status_message(const glint::Status& s) { return s.message(); }
template <class T>
const std::string& glint_status_message(const glint::Result<T>& r) {
  return r.message();
}
