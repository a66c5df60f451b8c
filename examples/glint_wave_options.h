// glint-wave's command line, apart from its main() so that the argument fuzzer parses it exactly as the
// tool does. The parser is glint_wave_options.cpp (tool_cli.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct WaveOptions {
  std::string init, out, obstacles, boundary = "reflective", device;
  uint64_t steps = 0;
  float k = 0, damping = 0;
  double dt = 1.0 / 60.0;
  uint32_t spongeWidth = 16;
  bool quiet = false;
  bool validation = false;
};

ParseOutcome parseWaveArguments(const std::vector<std::string>& arguments, WaveOptions& options,
                                std::ostream& out, std::ostream& err);

}  // namespace glint::tools
