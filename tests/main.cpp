// The test main: Catch2 with exceptions disabled (the core is tested the way engines build it), and a
// last check that no validation message arrived at any time, including device destruction.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>

namespace glint::test {
uint32_t totalValidationMessages();
void shutdown();
}  // namespace glint::test

int main(int argc, char** argv) {
  const int failed = Catch::Session().run(argc, argv);
  glint::test::shutdown();
  if (glint::test::totalValidationMessages() != 0) {
    std::fprintf(stderr, "FAILED: %u validation message(s) during the run (see above)\n",
                 glint::test::totalValidationMessages());
    return failed != 0 ? failed : 1;
  }
  return failed;
}
