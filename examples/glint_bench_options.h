// glint-bench's command line, apart from its main() so that the argument fuzzer parses it exactly as the
// tool does. The parser is glint_bench_options.cpp (tool_cli.h).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

struct BenchOptions {
  std::string jsonPath, device;
  bool quick = false, waveOnly = false;
  bool coldShaderCache = false;  // MESA_SHADER_CACHE_DISABLE=true before the device is created
  bool validation = false;
  uint32_t runs = 0, frames = 0;  // 0: the default for the mode
  std::vector<uint32_t> sizes = {128, 256, 512, 1024, 2048};  // WaveSim grid sides timed; growth is against the first
  uint32_t substeps = 0;          // WaveSimDesc::substepsPerDispatch of the blocked column, start-up and the pond's
  std::string blockedKernel = "automatic";  // WaveSimDesc::blockedKernel of the blocked column and start-up
  uint32_t stripRows = 0;         // WaveSimDesc::stripRows of the blocked column (0: automatic)
  uint32_t startupThreads = 1;    // 2: the start-up objects are created on two threads at once
  std::string only = "all";
};

ParseOutcome parseBenchArguments(const std::vector<std::string>& arguments, BenchOptions& o, std::ostream& out,
                                 std::ostream& err);

}  // namespace glint::tools
