#include "glint_toksvig_compare_options.h"

#include <cstdio>
#include <string>

#include "tool_cli_app.h"

namespace glint::tools {

ParseOutcome parseToksvigCompareArguments(const std::vector<std::string>& arguments, ToksvigCompareOptions& options,
                                          std::ostream& out, std::ostream& err) {
  CLI::App app{"Before and after: renormalized normal-map mips against Toksvig, measured against the ground truth.",
               "glint-toksvig-compare"};
  app.add_option("--map", options.map, "tangent-space normal map file (OpenGL green)")->capture_default_str();
  app.add_option("--synthetic", options.synthetic, "use a synthetic band-limited noise map of this size instead");
  app.add_option("--crop", options.crop, "use only the top-left N x N texels of the map");
  app.add_option("--min-gain", options.minGain,
                 "fail (exit 3) if float64 Toksvig's gain is below this fraction at some level >= 2");
  app.add_flag("--directx", options.directX, "the map's green channel points down (DirectX convention)");
  app.add_option("--json", options.json, "write the table as JSON to this file");
  app.add_option("--max-gain-loss", options.maxGainLoss,
                 "fail (exit 3) if the library path's gain is more than this fraction below float64's");
  addDeviceOption(app, options.device);
  app.add_flag("--validate", options.validation, "enable the Khronos validation layer");
  app.add_option("--png", options.png, "render the before/after image to this PNG");
  app.add_option("--panel-width", options.panelWidth, "image: width of each of the 4 panels")->capture_default_str();
  app.add_option("--panel-height", options.panelHeight, "image: height")->capture_default_str();
  app.add_option("--gt-side", options.gtSide, "image: ground truth takes side^2 samples a pixel")->capture_default_str();
  app.add_option("--image-exponent", options.imageExponent, "image: Blinn-Phong exponent, 16, 40 or 128")
      ->capture_default_str();
  app.add_option("--tiles-per-unit", options.tilesPerUnit, "image: map repeats per camera height")->capture_default_str();
  const ParseOutcome outcome = parseCommandLine(app, arguments, out, err);
  if (!outcome.run) return outcome;
  if (options.imageExponent != 16 && options.imageExponent != 40 && options.imageExponent != 128)
  {
    char text[32];
    std::snprintf(text, sizeof text, "%g", double(options.imageExponent));
    return badArgument(app.get_name(), std::string("--image-exponent ") + text + ": must be 16, 40 or 128", err, 2);
  }
  if (options.panelWidth < 8 || options.panelHeight < 8 || options.gtSide < 1)
    return badArgument(app.get_name(), "--panel-width, --panel-height must be >= 8 and --gt-side >= 1", err, 2);
  // Upper bounds: the image is 4 panels wide (the device's maxImageDimension2D is checked when it is
  // drawn), the ground truth takes side^2 samples a pixel, and the synthetic map's float64 copies take
  // about 100 bytes a texel.
  if (options.panelWidth > kMaxPanelSide || options.panelHeight > kMaxPanelSide)
    return badArgument(app.get_name(), "--panel-width, --panel-height must be <= " + std::to_string(kMaxPanelSide),
                       err, 2);
  if (options.gtSide > kMaxGroundTruthSide)
    return badArgument(app.get_name(), "--gt-side must be <= " + std::to_string(kMaxGroundTruthSide), err, 2);
  if (options.synthetic > kMaxSyntheticSize)
    return badArgument(app.get_name(), "--synthetic must be <= " + std::to_string(kMaxSyntheticSize), err, 2);
  return outcome;
}

}  // namespace glint::tools
