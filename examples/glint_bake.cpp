// glint-bake: offline baking for asset pipelines. Each subcommand lives in its own bake_<name>.cpp and
// registers itself here; this file only dispatches.
#include <cstdio>
#include <string>

#include "bake_commands.h"
#include "tool_cli.h"

int main(int argc, char** argv) {
  CLI::App app{"glint-bake: bakes glint's textures offline (run a subcommand with --help for its options)."};
  app.require_subcommand(1);
  // One line on bad input, as every glint tool does (tool_cli.h: control characters escaped).
  app.failure_message([](const CLI::App*, const CLI::Error& error) {
    return std::string("glint-bake: ") + glint::tools::oneLine(error.what()) + " (see --help)\n";
  });
  int exitCode = 0;
  glint::bake::addMipsCommand(app, exitCode);
  glint::bake::addLutCommand(app, exitCode);
  CLI11_PARSE(app, argc, argv);
  return exitCode;
}
