#include "glint_bench_options.h"

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseBenchArguments(const std::vector<std::string>& arguments, BenchOptions& o, std::ostream& out,
                                 std::ostream& err) {
  CLI::App app{"glint-bench: times glint's GPU work beside a bare stencil shader and the CPU references.", "glint-bench"};
  app.add_option("--json", o.jsonPath, "also write the figures as JSON to this file");
  app.add_flag("--quick", o.quick, "a short run (fewer steps, runs and frames) for smoke tests");
  app.add_option("--runs", o.runs, "timed runs per figure after the warm-up (default 7, --quick 3)")
      ->check(CLI::Range(1u, 1000u));
  app.add_option("--frames", o.frames, "pond frames to time (default 60, --quick 8)")->check(CLI::Range(1u, 100000u));
  app.add_option("--sizes", o.sizes,
                 "WaveSim grid sides to time, comma-separated, 16 to 4096 (default 128,256,512,1024,2048; the growth "
                 "column is against the first)")
      ->delimiter(',')
      ->check(CLI::Range(16u, 4096u));
  app.add_flag("--wave-only", o.waveOnly, "time only WaveSim (start-up, steps, the pond frame)");
  app.add_option("--substeps", o.substeps, "WaveSimDesc.substepsPerDispatch of the blocked column, the start-up WaveSim and the pond's simulation in the pond frame and seed figures (default 0: for the blocked column the most its kernel takes, 8 for the strips and 4 for the tiles, which automatic takes on a GPU; WaveSim's automatic choice at start-up; for the pond, 2 on a CPU device and automatic elsewhere)")
      ->check(CLI::Range(0u, 8u));
  app.add_option("--blocked-kernel", o.blockedKernel,
                 "WaveSimDesc.blockedKernel of the blocked column and of the start-up WaveSim: automatic (the default), "
                 "strips or tiles (the pond keeps automatic)")
      ->check(CLI::IsMember({"automatic", "strips", "tiles"}));
  app.add_option("--strip-rows", o.stripRows,
                 "WaveSimDesc.stripRows of the blocked column: 0 (automatic, the default), 64, 128 or 256 (the register "
                 "strips only)")
      ->check(CLI::IsMember({0u, 64u, 128u, 256u}));
  app.add_flag("--cold-shader-cache", o.coldShaderCache,
               "set MESA_SHADER_CACHE_DISABLE=true before creating the device, so that first use pays the driver's "
               "shader compile as on a fresh machine (Mesa drivers such as lavapipe)");
  app.add_option("--startup-threads", o.startupThreads,
                 "threads that create the start-up objects: 1 (one after another, the default) or 2 (WaveSim on a second "
                 "thread while ToksvigMipGenerator and SpecularLutBaker are made on the first, as an engine's job system would)")
      ->check(CLI::Range(1u, 2u));
  addDeviceOption(app, o.device);
  app.add_flag("--validate", o.validation,
               "Khronos validation and synchronization validation; any message fails the run (the figures then "
               "include the layer's cost)");
  app.add_option("--only", o.only, "what to time: all, toksvig (start-up, mip chains and LUT only) or startup")
      ->check(CLI::IsMember({"all", "toksvig", "startup"}));
  ParseOutcome outcome = parseCommandLine(app, arguments, out, err);
  if (outcome.run && o.sizes.empty()) return badArgument("glint-bench", "--sizes: give at least one grid side", err, 2);
  return outcome;
}

}  // namespace glint::tools
