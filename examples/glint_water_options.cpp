#include "glint_water_options.h"

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseWaterArguments(const std::vector<std::string>& arguments, WaterOptions& o, std::ostream& out,
                                 std::ostream& err) {
  CLI::App app{"glint-water: renders the glint pond headless and writes PNG frames.", "glint-water"};
  app.add_option("--width", o.width, "image width")->check(CLI::Range(16u, 8192u));
  app.add_option("--height", o.height, "image height")->check(CLI::Range(16u, 8192u));
  app.add_option("--frames", o.frames, "frames to render (at 60 per simulated second)")->check(CLI::Range(1u, 1000000u));
  app.add_option("--every", o.every, "write every k-th frame (and always the last)")->check(CLI::Range(1u, 1000000u));
  app.add_option("--grid", o.grid, "simulation cells per side")->check(CLI::Range(8u, 4096u));
  app.add_option("--out", o.out, "directory for the PNG frames");
  addDeviceOption(app, o.device);
  app.add_flag("--validate", o.validation, "Khronos validation and synchronization validation; any message fails the run");
  app.add_flag("--no-boat", o.noBoat, "no boat (for comparisons)");
  app.add_flag("--no-rain", o.noRain, "no rain");
  return parseCommandLine(app, arguments, out, err);
}

}  // namespace glint::tools
