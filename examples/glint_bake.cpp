// glint-bake: offline baking for asset pipelines. Each subcommand lives in its own bake_<name>.cpp; this
// file only parses (glint_bake_options.h) and dispatches.
#include <iostream>
#include <string>
#include <vector>

#include "bake_commands.h"

int main(int argc, char** argv) {
  glint::tools::BakeOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseBakeArguments(std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  switch (options.command) {
    case glint::tools::BakeOptions::Command::mips: return glint::bake::runMips(options.mips);
    case glint::tools::BakeOptions::Command::lut: return glint::bake::runLut(options.lut);
  }
  return 1;
}
