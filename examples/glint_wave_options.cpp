#include "glint_wave_options.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseWaveArguments(const std::vector<std::string>& arguments, WaveOptions& options,
                                std::ostream& out, std::ostream& err) {
  CLI::App app{"Runs the WaveSim height-field water simulation headless on the GPU and writes the final height.",
               "glint-wave"};
  app.add_option("--init", options.init, "initial height: an EXR (or any image) whose first channel is h, at rest")
      ->required();
  app.add_option("--steps", options.steps, "number of steps, each one update of the rule")->required();
  app.add_option("--k", options.k, "k = (c dt / dx)^2 per step, in (0, 0.5]")->required();
  app.add_option("--damping", options.damping, "damping G per second: each step multiplies the velocity by exp(-G * dt)");
  app.add_option("--dt", options.dt, "step length in seconds, for the damping (default 1/60)");
  app.add_option("--boundary", options.boundary, "boundary of all four edges")
      ->check(CLI::IsMember({"reflective", "fixed", "periodic", "absorbing", "sponge"}));
  app.add_option("--sponge-width", options.spongeWidth, "width of the sponge band in cells (--boundary sponge)");
  app.add_option("--obstacles", options.obstacles,
                 "obstacle mask image of the grid's size: first channel > 0.5 is an obstacle");
  app.add_option("--out", options.out, "final height: a single-channel 32-bit float EXR")->required();
  addDeviceOption(app, options.device);
  app.add_flag("--quiet", options.quiet, "no progress and no summary");
  app.add_flag("--validate", options.validation,
               "Khronos validation and synchronization validation; any message fails the run");
  const ParseOutcome outcome = parseCommandLine(app, arguments, out, err);
  if (!outcome.run) return outcome;
  auto number = [](double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return std::string(text);
  };
  // k = 0 would make WaveSim derive k from its default physics instead.
  if (!(options.k > 0.0f) || !std::isfinite(options.k))
    return badArgument(app.get_name(), "--k " + number(options.k) + ": must be in (0, 0.5]", err);
  if (!(options.dt > 0) || !std::isfinite(options.dt))
    return badArgument(app.get_name(), "--dt " + number(options.dt) + ": must be a positive number of seconds", err);
  // Heights are signed floats: an 8-bit format would clamp every trough to 0 and still succeed.
  std::string extension = std::filesystem::path(options.out).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension != ".exr")
    return badArgument(app.get_name(),
                       "--out " + options.out + ": must name an .exr file (heights are signed 32-bit floats)",
                       err);
  return outcome;
}

}  // namespace glint::tools
