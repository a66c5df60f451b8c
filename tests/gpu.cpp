#include "gpu.h"

#include "context_state.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace glint::test {

namespace {

std::atomic<uint32_t> g_total{0};
std::mutex g_mutex;
std::string g_last;
std::vector<std::string> g_tolerated;
uint32_t g_toleratedSeen = 0;

void onValidation(MessageSeverity severity, const char* message, void*) {
  {
    std::lock_guard lock(g_mutex);
    for (const std::string& tolerated : g_tolerated) {
      if (tolerated == message) {
        ++g_toleratedSeen;
        return;
      }
    }
    g_last = message;
  }
  g_total.fetch_add(1);
  std::fprintf(stderr, "validation %s: %s\n", severity == MessageSeverity::error ? "error" : "warning", message);
}

std::optional<HeadlessDevice>& storage() {
  static std::optional<HeadlessDevice> instance;
  return instance;
}

}  // namespace

HeadlessDevice& device() {
  std::optional<HeadlessDevice>& held = storage();
  if (!held) {
    HeadlessDesc desc;
    desc.validation = true;
    desc.synchronizationValidation = true;
    desc.validationCallback = &onValidation;
    // Everything glint creates on the test device is counted (tests/resource_ledger.h).
    desc.adjustContextDesc = [](ContextDesc& contextDesc) { ledger().install(contextDesc); };
    Result<HeadlessDevice> created = HeadlessDevice::create(desc);
    if (!created) {
      std::fprintf(stderr, "cannot create the test device: %s\n", created.message().c_str());
      std::abort();
    }
    held.emplace(std::move(created).value());
  }
  return *held;
}

Context& context() { return device().context(); }

uint32_t totalValidationMessages() { return g_total.load(); }

GpuTest::GpuTest() {
  device();
  messagesAtStart_ = g_total.load();
  ledgerAtStart_ = ledger().snapshot();
}

GpuTest::~GpuTest() {
  {
    std::lock_guard lock(g_mutex);
    INFO("last validation message: " << g_last);
    CHECK(g_total.load() - messagesAtStart_ == 0);
  }
  // Whatever the test created through glint, it destroyed, with the allocator it was given.
  const LedgerSnapshot end = ledger().snapshot();
  INFO("left behind by the test: " << end.differenceFrom(ledgerAtStart_));
  CHECK(end == ledgerAtStart_);
}

ToleratedMessages::ToleratedMessages(std::vector<std::string> messages) {
  std::lock_guard lock(g_mutex);
  g_tolerated = std::move(messages);
  g_toleratedSeen = 0;
}

ToleratedMessages::~ToleratedMessages() {
  std::lock_guard lock(g_mutex);
  g_tolerated.clear();
}

uint32_t ToleratedMessages::seen() const {
  std::lock_guard lock(g_mutex);
  return g_toleratedSeen;
}

ComputeOnlyQueue::ComputeOnlyQueue() : realFlags_(context().state().queueFlags) {
  context().state().queueFlags = VK_QUEUE_COMPUTE_BIT | VK_QUEUE_TRANSFER_BIT;
}

ComputeOnlyQueue::~ComputeOnlyQueue() { context().state().queueFlags = realFlags_; }

// Destroys the device before static destruction ends, so the layer can report leaks while it still
// can; called by the test main after the run.
void shutdown() { storage().reset(); }

}  // namespace glint::test
