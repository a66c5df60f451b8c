// glint-bake's subcommands, one registration function each (bake_<name>.cpp). Each adds its
// subcommand to the app and, when that subcommand runs, stores its exit code in `exitCode` (after
// printing one line to stderr when it failed).
#pragma once

#include <CLI/CLI.hpp>

namespace glint::bake {

// glint-bake mips: a normal map's Toksvig mip chain (and derived maps) into EXR files.
void addMipsCommand(CLI::App& app, int& exitCode);

// glint-bake lut: the Toksvig specular lookup table (SpecularLutBaker), one subimage per exponent.
void addLutCommand(CLI::App& app, int& exitCode);

}  // namespace glint::bake
