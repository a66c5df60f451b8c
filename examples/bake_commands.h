// glint-bake's subcommands, one registration function each (bake_<name>.cpp). Each adds its
// subcommand to the app and, when that subcommand runs, stores its exit code in `exitCode`.
#pragma once

#include <CLI/CLI.hpp>

namespace glint::bake {

// glint-bake mips: a normal map's Toksvig mip chain (and derived maps) into EXR files.
void addMipsCommand(CLI::App& app, int& exitCode);

}  // namespace glint::bake
