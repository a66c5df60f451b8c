// glint-bake's command line (its subcommands mips and lut), apart from its main() so that the argument
// fuzzer parses it exactly as the tool does. The parser is glint_bake_options.cpp (tool_cli.h); the
// subcommands run in bake_<name>.cpp.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "tool_cli.h"

namespace glint::tools {

// glint-bake mips: a normal map's Toksvig mip chain (and derived maps) into EXR files.
struct BakeMipsOptions {
  std::string input;
  std::string output;
  std::string encoding = "auto";
  std::string green = "opengl";
  bool noRenormalize = false;
  float exponent = 0.0f;
  std::string roughnessOutput;
  float baseRoughness = -1.0f;  // --base-alpha, a GGX alpha; < 0: not given
  std::string roughnessMap;
  std::string roughnessUnit = "perceptual";
  uint32_t roughnessChannel = 0;
  bool cpu = false;
  std::string path = "single-pass";
  std::string device;
  bool validate = false;
  uint32_t timeRuns = 0;
  bool quiet = false;
};

// glint-bake lut: the Toksvig specular lookup table (SpecularLutBaker), one subimage per exponent.
struct BakeLutOptions {
  std::vector<float> exponents;  // each finite and > 0
  uint32_t size = 128;           // >= 2; the device's limit is checked when it runs
  std::string format = "r16f";   // r16f or r32f
  std::string layout = "warped"; // seed or warped
  std::string out;
  std::string device;
  bool validation = false;
};

struct BakeOptions {
  enum class Command { mips, lut };
  Command command = Command::mips;  // the subcommand given (exactly one is required)
  BakeMipsOptions mips;
  BakeLutOptions lut;
};

// Bad input is one line, "glint-bake: ..." for what CLI11 finds and "glint-bake <subcommand>: ..." for
// the checks after it; exit code 2 for the lut's values, as its run's own checks, else CLI11's or 1.
ParseOutcome parseBakeArguments(const std::vector<std::string>& arguments, BakeOptions& options, std::ostream& out,
                                std::ostream& err);

}  // namespace glint::tools
