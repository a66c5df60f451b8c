// The subcommands of glint-bake, each in its own file; examples/glint_bake.cpp dispatches to them.
//
// Each add*Command adds its subcommand to the app with a callback that does the work. A callback that
// fails prints one line to stderr ("glint-bake <command>: ...") and throws CLI::RuntimeError(exit code),
// which the dispatcher turns into the process's exit code without printing anything more.
#pragma once

#include <CLI/CLI.hpp>

// glint-bake lut: the Toksvig specular lookup table (SpecularLutBaker), one subimage per exponent.
void addLutCommand(CLI::App& app);

// glint-bake mips: a normal map's Toksvig mip chain (ToksvigMipGenerator), and its factor and GGX chains.
void addMipsCommand(CLI::App& app);
