#include "glint_water_viewer_options.h"

#include <string>

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseWaterViewerArguments(const std::vector<std::string>& arguments, WaterViewerOptions& o,
                                       std::ostream& out, std::ostream& err) {
  CLI::App app{"The glint pond in a window: WaveSim water you can poke.", "glint-water-viewer"};
  app.add_option("--width", o.width, "window width")->check(CLI::Range(64u, 8192u));
  app.add_option("--height", o.height, "window height")->check(CLI::Range(64u, 8192u));
  app.add_option("--grid", o.grid, "simulation cells per side")->check(CLI::Range(8u, 4096u));
  app.add_option("--frames", o.frames, "render this many frames, then exit (0: until the window closes)");
  CLI::Option* shot = app.add_option("--screenshot-frame", o.screenshotFrame,
                                     "after this frame, write --marker and show the frame until the marker is removed");
  CLI::Option* marker = app.add_option("--marker", o.marker,
                                       "file written after --screenshot-frame (for tests that capture the window, then remove it)");
  shot->needs(marker);
  marker->needs(shot);
  addDeviceOption(app, o.device);
  app.add_flag("--validate", o.validation, "enable the Khronos validation layer (and synchronization validation)");
  const ParseOutcome outcome = parseCommandLine(app, arguments, out, err);
  if (!outcome.run) return outcome;
  if (o.screenshotFrame == 0 && !o.marker.empty())
    return badArgument(app.get_name(), "--screenshot-frame 0: the frame to hold must be 1 or later", err);
  if (o.frames != 0 && o.screenshotFrame > o.frames)
    return badArgument(app.get_name(),
                       "--screenshot-frame " + std::to_string(o.screenshotFrame) + ": after the last of --frames " +
                           std::to_string(o.frames),
                       err);
  return outcome;
}

}  // namespace glint::tools
