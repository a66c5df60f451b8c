// glint-water's command line, apart from its main() so that the argument fuzzer parses it exactly as the
// tool does. The parser is glint_water_options.cpp (tool_cli.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct WaterOptions {
  uint32_t width = 1280, height = 720, frames = 120, every = 40, grid = 128;
  std::string out = "water-frames", device;
  bool validation = false, noBoat = false, noRain = false;
};

ParseOutcome parseWaterArguments(const std::vector<std::string>& arguments, WaterOptions& o, std::ostream& out,
                                 std::ostream& err);

}  // namespace glint::tools
