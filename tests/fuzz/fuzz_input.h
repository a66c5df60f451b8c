// Reading a fuzz input as typed values, identically in the libFuzzer targets and in their replays (so it
// compiles with any compiler: no libFuzzer header).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>

// A broken promise of the code under test: report it and crash, so libFuzzer keeps the input (and the
// replay test fails on it).
#define GLINT_FUZZ_CHECK(condition, ...)                                  \
  do {                                                                    \
    if (!(condition)) {                                                   \
      std::fprintf(stderr, "fuzz check failed: %s: ", #condition);        \
      std::fprintf(stderr, __VA_ARGS__);                                  \
      std::fputc('\n', stderr);                                           \
      std::abort();                                                       \
    }                                                                     \
  } while (0)

namespace glint::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  bool empty() const { return offset_ >= size_; }
  // 0 once the input is used up.
  uint8_t takeByte() { return empty() ? 0 : data_[offset_++]; }
  bool takeBool() { return (takeByte() & 1) != 0; }
  // Little-endian; bytes past the end are 0. Any value of the type, so that limits and the overflows
  // just past them are reachable.
  uint32_t takeUint32() {
    uint32_t value = 0;
    for (int i = 0; i < 4; ++i) value |= uint32_t(takeByte()) << (8 * i);
    return value;
  }
  // Any bit pattern: NaN, infinities and denormals included.
  float takeFloat() {
    const uint32_t bits = takeUint32();
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  template <class T, size_t N>
  const T& pick(const T (&choices)[N]) {
    return choices[takeByte() % N];
  }
  // What is left, consumed.
  std::span<const uint8_t> takeRest() {
    std::span<const uint8_t> rest(data_ + std::min(offset_, size_), size_ - std::min(offset_, size_));
    offset_ = size_;
    return rest;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t offset_ = 0;
};

}  // namespace glint::fuzz
