// glint-toksvig-compare's command line, apart from its main() so that the argument fuzzer parses it
// exactly as the tool does. The parser is glint_toksvig_compare_options.cpp (tool_cli.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

// The map the tool reads without --map: examples/CMakeLists.txt defines it for glint_tool_options and
// everything that links it, so that every translation unit sees the same default (no fallback here, which
// would give ToksvigCompareOptions two definitions).
#ifndef GLINT_DEFAULT_NORMAL_MAP
#error "GLINT_DEFAULT_NORMAL_MAP: link glint_tool_options, which defines it"
#endif

namespace glint::tools {

// The largest --panel-width and --panel-height, --gt-side and --synthetic the parser accepts.
inline constexpr uint32_t kMaxPanelSide = 4096;
inline constexpr uint32_t kMaxGroundTruthSide = 64;
inline constexpr uint32_t kMaxSyntheticSize = 4096;

struct ToksvigCompareOptions {
  std::string map = GLINT_DEFAULT_NORMAL_MAP;
  uint32_t synthetic = 0;
  uint32_t crop = 0;
  double minGain = -1;
  std::string json;
  std::string device;
  bool validation = false;
  bool directX = false;
  double maxGainLoss = -1;
  uint32_t minLevel = 1;
  std::string png;
  uint32_t panelWidth = 480;
  uint32_t panelHeight = 270;
  uint32_t gtSide = 16;
  float imageExponent = 128;
  float tilesPerUnit = 1.0f;
};

ParseOutcome parseToksvigCompareArguments(const std::vector<std::string>& arguments, ToksvigCompareOptions& options,
                                          std::ostream& out, std::ostream& err);

}  // namespace glint::tools
