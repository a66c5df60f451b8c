#include "glint_bake_options.h"

#include <cmath>
#include <cstdlib>

#include "tool_cli_app.h"

namespace glint::tools {

namespace {

void addMipsOptions(CLI::App& mips, BakeMipsOptions& o) {
  mips.add_option("input", o.input, "normal map (PNG, TGA, JPEG, TIFF, EXR, ...)")->required();
  mips.add_option("--out", o.output, "the chain, an .exr (or .tif) file")->required();
  mips.add_option("--encoding", o.encoding,
                  "how the file holds normals: rgb8 (8-bit RGB or RGBA, 2c/255 - 1), rg8 or rg16 (x, y; z "
                  "reconstructed), rgb16 (16-bit RGB or RGBA), rgba16f or rgba32f (signed x, y, z), auto (from the "
                  "file's type and channels)")
      ->check(CLI::IsMember({"auto", "rgb8", "rg8", "rg16", "rgb16", "rgba16f", "rgba32f"}))
      ->capture_default_str();
  mips.add_option("--green", o.green, "green convention: opengl (+y up) or directx (+y down, negated on read)")
      ->check(CLI::IsMember({"opengl", "directx"}))
      ->capture_default_str();
  mips.add_flag("--no-renormalize", o.noRenormalize, "average the base normals as decoded, not renormalized");
  mips.add_option("--exponent", o.exponent, "Blinn-Phong exponent S: adds ft and ft * S per level")
      ->check(CLI::Range(1e-6f, 65504.0f));
  mips.add_option("--roughness", o.roughnessOutput, "also write the GGX alpha' chain to this .exr");
  mips.add_option("--base-alpha", o.baseRoughness,
                  "with --roughness: one GGX alpha (perceptual roughness squared) for the whole map")
      ->check(CLI::Range(0.0f, 1.0f));
  mips.add_option("--roughness-map", o.roughnessMap,
                  "with --roughness: a roughness map of the normal map's size (its alpha^2 is averaged per level)");
  mips.add_option("--roughness-unit", o.roughnessUnit, "what the roughness map holds: perceptual or alpha")
      ->check(CLI::IsMember({"perceptual", "alpha"}))
      ->capture_default_str();
  mips.add_option("--roughness-channel", o.roughnessChannel, "the roughness map's channel (glTF: 1)")
      ->check(CLI::Range(0u, 3u))
      ->capture_default_str();
  mips.add_flag("--cpu", o.cpu, "bake with the CPU reference instead of the GPU");
  mips.add_option("--path", o.path, "GPU algorithm: single-pass or per-level (the same result)")
      ->check(CLI::IsMember({"single-pass", "per-level"}))
      ->capture_default_str();
  addDeviceOption(mips, o.device);
  mips.add_flag("--validate", o.validate, "run with the Khronos validation layer; any message fails");
  mips.add_option("--time", o.timeRuns, "also time N more runs of the GPU chain beside the CPU reference");
  mips.add_flag("--quiet", o.quiet, "print nothing but errors");
}

// The combinations CLI11 cannot check; an empty string when there is nothing wrong.
std::string mipsProblem(const BakeMipsOptions& o) {
  if (!o.roughnessOutput.empty() && (o.baseRoughness >= 0.0f) == !o.roughnessMap.empty())
    return "--roughness needs one of --base-alpha and --roughness-map";
  if (o.roughnessOutput.empty() && (o.baseRoughness >= 0.0f || !o.roughnessMap.empty()))
    return "--base-alpha and --roughness-map need --roughness OUT.exr to write to";
  if (o.cpu && o.timeRuns > 0) return "--time measures the GPU chain: drop --cpu";
  return {};
}

// The lut's values, from --exponent's texts; an empty string when there is nothing wrong.
std::string lutProblem(const std::vector<std::string>& exponentTexts, BakeLutOptions& o) {
  for (const std::string& text : exponentTexts) {
    char* end = nullptr;
    const float s = std::strtof(text.c_str(), &end);
    if (text.empty() || end == nullptr || *end != '\0') return "--exponent '" + text + "': not a number";
    if (!std::isfinite(s) || !(s > 0.0f)) return "--exponent " + text + ": must be finite and > 0";
    o.exponents.push_back(s);
  }
  if (o.format != "r16f" && o.format != "r32f") return "--format " + o.format + ": must be r16f or r32f";
  if (o.layout != "seed" && o.layout != "warped") return "--layout " + o.layout + ": must be seed or warped";
  if (o.size < 2) return "--size " + std::to_string(o.size) + ": must be at least 2";
  return {};
}

}  // namespace

ParseOutcome parseBakeArguments(const std::vector<std::string>& arguments, BakeOptions& options, std::ostream& out,
                                std::ostream& err) {
  CLI::App app{"glint-bake: bakes glint's textures offline (run a subcommand with --help for its options).",
               "glint-bake"};
  app.require_subcommand(1);
  CLI::App* mips = app.add_subcommand(
      "mips",
      "Bakes a normal map's Toksvig mip chain: one EXR subimage per level, R, G, B = the average normal (not "
      "renormalized), A = 1 - its length. --exponent adds channels toksvig.ft and toksvig.fts (ft and ft * S); "
      "--roughness writes the GGX alpha' chain (channel Y) to a second file.");
  addMipsOptions(*mips, options.mips);

  BakeLutOptions& lutOptions = options.lut;
  std::vector<std::string> exponentTexts;
  CLI::App* lut = app.add_subcommand(
      "lut", "Bake the Toksvig specular lookup table (one subimage per exponent) and print its lookup error.");
  lut->add_option("--exponent", exponentTexts, "Blinn-Phong exponent(s) s > 0, comma-separated")
      ->required()
      ->delimiter(',');
  lut->add_option("--size", lutOptions.size, "texels per side, 2 .. the device's maxImageDimension2D")
      ->capture_default_str();
  lut->add_option("--format", lutOptions.format, "GPU storage: r16f or r32f (the file is always 32-bit float)")
      ->capture_default_str();
  lut->add_option("--layout", lutOptions.layout, "seed (the slide's x, y axes) or warped (glint's)")
      ->capture_default_str();
  lut->add_option("--out", lutOptions.out, "output file with one subimage per exponent (.exr or .tif)")->required();
  addDeviceOption(*lut, lutOptions.device);
  lut->add_flag("--validate", lutOptions.validation, "enable the Khronos validation layer");

  const ParseOutcome outcome = parseCommandLine(app, arguments, out, err);
  if (!outcome.run) return outcome;
  if (mips->parsed()) {
    options.command = BakeOptions::Command::mips;
    const std::string problem = mipsProblem(options.mips);
    if (!problem.empty()) return badArgument("glint-bake mips", problem, err, 1);
  } else {
    options.command = BakeOptions::Command::lut;
    const std::string problem = lutProblem(exponentTexts, lutOptions);
    if (!problem.empty()) return badArgument("glint-bake lut", problem, err, 2);
  }
  return outcome;
}

}  // namespace glint::tools
