#include "glint_water_viewer_options.h"

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseWaterViewerArguments(const std::vector<std::string>& arguments, WaterViewerOptions& o,
                                       std::ostream& out, std::ostream& err) {
  CLI::App app{"The glint pond in a window: WaveSim water you can poke.", "glint-water-viewer"};
  app.add_option("--width", o.width, "window width")->check(CLI::Range(64u, 8192u));
  app.add_option("--height", o.height, "window height")->check(CLI::Range(64u, 8192u));
  app.add_option("--grid", o.grid, "simulation cells per side")->check(CLI::Range(8u, 4096u));
  app.add_option("--frames", o.frames, "render this many frames, then exit (0: until the window closes)");
  app.add_option("--screenshot-frame", o.screenshotFrame, "after this frame, write --marker and show the frame until the marker is removed");
  app.add_option("--marker", o.marker, "file written after --screenshot-frame (for tests that capture the window, then remove it)");
  addDeviceOption(app, o.device);
  app.add_flag("--validate", o.validation, "enable the Khronos validation layer (and synchronization validation)");
  return parseCommandLine(app, arguments, out, err);
}

}  // namespace glint::tools
