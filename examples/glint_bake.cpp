// glint-bake: offline baking for asset pipelines. Each subcommand lives in its own bake_<name>.cpp; this
// file only parses (glint_bake_options.h), dispatches and reports a failure as one line.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "bake_commands.h"

int main(int argc, char** argv) {
  using Command = glint::tools::BakeOptions::Command;
  glint::tools::BakeOptions options;
  const glint::tools::ParseOutcome parsed =
      glint::tools::parseBakeArguments(std::vector<std::string>(argv + 1, argv + argc), options, std::cout, std::cerr);
  if (!parsed.run) return parsed.exitCode;
  const char* command = options.command == Command::mips ? "mips" : "lut";
  try {
    if (options.command == Command::mips)
      glint::bake::runMips(options.mips);
    else
      glint::bake::runLut(options.lut);
  } catch (const glint::bake::Failure& failure) {
    std::fprintf(stderr, "glint-bake %s: %s\n", command, failure.message.c_str());
    return failure.exitCode;
  } catch (const std::exception& error) {  // OpenImageIO or the standard library, e.g. out of memory
    std::fprintf(stderr, "glint-bake %s: %s\n", command, error.what());
    return 1;
  }
  return 0;
}
