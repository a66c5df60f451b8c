// glint-bake: bakes glint's tables and maps offline, on the headless device (lavapipe by default).
// A thin dispatcher: each subcommand lives in its own file (bake_commands.h).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "bake_commands.h"

int main(int argc, char** argv) {
  CLI::App app{"glint-bake: bakes glint's tables and maps offline (GLINT_DEVICE picks the device)."};
  app.require_subcommand(1);
  addLutCommand(app);
  addMipsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // a subcommand failed and has said why
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "glint-bake: %s (see --help)\n", e.what());
    return e.get_exit_code();
  }
  return 0;
}
