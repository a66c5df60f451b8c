// glint-sanitizer-canary <heap-buffer-overflow|signed-integer-overflow|leak>: a deliberate bug, made
// after a real GPU run (validation layer on, the self-test kernel built and dispatched on lavapipe), so
// the sanitizer tests prove that the sanitizer build, with its run-time options, suppressions and kept
// libraries, still reports a bug of ours. Built and run only when GLINT_SANITIZE is on.
#include <glint/headless.h>

#include <climits>
#include <cstdio>
#include <cstring>
#include <memory>

#include "../self_test_kernel.h"

namespace {

// Kept out of line and behind volatile so that the compiler cannot see the bug and remove it.
volatile int g_index = 16;
volatile int g_addend = 1;
void* volatile g_lost = nullptr;

int heapBufferOverflow() {
  std::unique_ptr<int[]> values(new int[16]);
  values[g_index] = 1;  // one past the end
  return values[0];
}

int signedIntegerOverflow() {
  int value = INT_MAX;
  value += g_addend;
  return value;
}

int leak() {
  g_lost = new int[64];
  g_lost = nullptr;  // the only pointer to it is gone
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: glint-sanitizer-canary heap-buffer-overflow|signed-integer-overflow|leak\n");
    return 2;
  }
  {
    glint::HeadlessDesc desc;
    desc.validation = true;
    glint::Result<glint::HeadlessDevice> device = glint::HeadlessDevice::create(desc);
    if (!device) {
      std::fprintf(stderr, "glint-sanitizer-canary: %s\n", device.message().c_str());
      return 2;
    }
    glint::Result<glint::test::SelfTestKernel> kernel = glint::test::SelfTestKernel::create(device->context().state());
    if (!kernel) {
      std::fprintf(stderr, "glint-sanitizer-canary: %s\n", kernel.message().c_str());
      return 2;
    }
    if (glint::Status status = device->submit([&](VkCommandBuffer cmd) { kernel->record(cmd); }); !status) {
      std::fprintf(stderr, "glint-sanitizer-canary: %s\n", status.message().c_str());
      return 2;
    }
  }
  if (std::strcmp(argv[1], "heap-buffer-overflow") == 0) return heapBufferOverflow();
  if (std::strcmp(argv[1], "signed-integer-overflow") == 0) return signedIntegerOverflow();
  if (std::strcmp(argv[1], "leak") == 0) return leak();
  std::fprintf(stderr, "glint-sanitizer-canary: unknown bug '%s'\n", argv[1]);
  return 2;
}
