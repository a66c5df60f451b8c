// Whether this test binary is the AddressSanitizer build (preset sanitize): gcc defines
// __SANITIZE_ADDRESS__, clang answers __has_feature(address_sanitizer). GLINT_TEST_ASAN is for #if;
// test::kSanitizerBuild for code, such as the tests that run a smaller sample of a CPU-bound sweep there.
#pragma once

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GLINT_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) && !defined(GLINT_TEST_ASAN)
#define GLINT_TEST_ASAN 1
#endif

namespace glint::test {
#ifdef GLINT_TEST_ASAN
inline constexpr bool kSanitizerBuild = true;
#else
inline constexpr bool kSanitizerBuild = false;
#endif
}  // namespace glint::test
