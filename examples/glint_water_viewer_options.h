// glint-water-viewer's command line, apart from its main() so that the argument fuzzer parses it exactly
// as the tool does. The parser is glint_water_viewer_options.cpp (tool_cli.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct WaterViewerOptions {
  uint32_t width = 1280, height = 720, grid = 128;
  uint32_t frames = 0;           // 0: until the window closes
  uint32_t screenshotFrame = 0;  // after this frame, write `marker` and hold the frame until it is removed
  std::string marker, device;
  bool validation = false;
};

ParseOutcome parseWaterViewerArguments(const std::vector<std::string>& arguments, WaterViewerOptions& o,
                                       std::ostream& out, std::ostream& err);

}  // namespace glint::tools
